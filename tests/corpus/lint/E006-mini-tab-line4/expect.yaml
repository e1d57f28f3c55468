# mini with: tab-line4
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 4, col: 1}
