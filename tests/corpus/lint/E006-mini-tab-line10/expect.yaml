# mini with: tab-line10
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 10, col: 1}
