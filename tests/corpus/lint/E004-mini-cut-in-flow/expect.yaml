# mini with: cut-in-flow
intent: E004
exit: 2
diagnostics:
  - {code: E004, line: 6, col: 1}
