# YAML-level trap: undefined-alias
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 2, col: 7}
