# YAML-level trap: latin1-name
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 2, col: 8}
