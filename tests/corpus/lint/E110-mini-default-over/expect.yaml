# mini with: default-over
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 18, col: 30}
