# YAML-level trap: nesting-100
intent: E005
exit: 2
diagnostics:
  - {code: E005, line: 1, col: 67}
