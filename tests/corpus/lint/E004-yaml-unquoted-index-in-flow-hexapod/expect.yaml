# YAML-level trap: unquoted-index-in-flow-hexapod
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 98, col: 42}
