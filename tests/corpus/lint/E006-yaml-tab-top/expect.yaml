# YAML-level trap: tab-top
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 3, col: 1}
