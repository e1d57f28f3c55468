# hexapod with: cut-in-flow
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 18, col: 1}
