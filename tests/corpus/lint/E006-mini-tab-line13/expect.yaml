# mini with: tab-line13
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 13, col: 1}
