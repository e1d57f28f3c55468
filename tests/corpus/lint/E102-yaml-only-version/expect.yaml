# YAML-level trap: only-version
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 1, col: 1}
  - {code: E102, line: 1, col: 1}
