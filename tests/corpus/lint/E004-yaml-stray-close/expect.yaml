# YAML-level trap: stray-close
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 3, col: 8}
