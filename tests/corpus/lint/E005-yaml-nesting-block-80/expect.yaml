# YAML-level trap: nesting-block-80
intent: E005
exit: 2
diagnostics:
  - {code: E005, line: 65, col: 129}
