# YAML-level trap: unclosed-quote
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 4, col: 1}
