# YAML-level trap: bool-on-key-value
intent: W106
exit: 1
diagnostics:
  - {code: W106, line: 2, col: 7}
