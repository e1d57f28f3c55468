# YAML-level trap: no-robot
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 1, col: 1}
