# YAML-level trap: three-documents
intent: E005
exit: 2
diagnostics:
  - {code: E005, line: 2, col: 1}
