# YAML-level trap: unclosed-brace
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 2, col: 10}
