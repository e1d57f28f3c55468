# YAML-level trap: only-marker
intent: E007
exit: 2
diagnostics:
  - {code: E007, line: 2, col: 1}
