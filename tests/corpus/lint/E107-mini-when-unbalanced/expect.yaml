# mini with: when-unbalanced
intent: E107
exit: 1
diagnostics:
  - {code: E107, line: 21, col: 93}
