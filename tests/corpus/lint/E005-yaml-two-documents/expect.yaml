# YAML-level trap: two-documents
intent: E005
exit: 2
diagnostics:
  - {code: E005, line: 27, col: 1}
