# mini with: version-2
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 1, col: 10}
