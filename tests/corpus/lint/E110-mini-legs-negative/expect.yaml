# mini with: legs-negative
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 4, col: 9}
