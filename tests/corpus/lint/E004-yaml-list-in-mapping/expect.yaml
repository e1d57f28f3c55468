# YAML-level trap: list-in-mapping
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 2, col: 1}
