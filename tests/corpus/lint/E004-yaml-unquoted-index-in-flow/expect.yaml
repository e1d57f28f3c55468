# YAML-level trap: unquoted-index-in-flow
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 21, col: 20}
