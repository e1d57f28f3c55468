# YAML-level trap: binary-png
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 3, col: 1}
