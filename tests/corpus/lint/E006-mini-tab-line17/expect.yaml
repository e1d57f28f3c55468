# mini with: tab-line17
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 17, col: 1}
