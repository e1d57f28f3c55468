# mini with: tab-line7
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 7, col: 1}
