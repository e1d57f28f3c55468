# YAML-level trap: top-scalar
intent: E007
exit: 2
diagnostics:
  - {code: E007, line: 1, col: 1}
