# YAML-level trap: alias-bomb
intent: E005
exit: 2
diagnostics:
  - {code: E005, line: 6, col: 44}
