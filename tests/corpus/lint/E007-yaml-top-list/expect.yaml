# YAML-level trap: top-list
intent: E007
exit: 2
diagnostics:
  - {code: E007, line: 1, col: 1}
