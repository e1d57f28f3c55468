# YAML-level trap: tab-mixed
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 3, col: 3}
