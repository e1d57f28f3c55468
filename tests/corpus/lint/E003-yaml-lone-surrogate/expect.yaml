# YAML-level trap: lone-surrogate
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 2, col: 10}
