# mini with: margin-negative
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 12, col: 17}
