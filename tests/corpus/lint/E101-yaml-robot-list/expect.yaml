# YAML-level trap: robot-list
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 2, col: 8}
