# mini with: for-garbage
intent: E107
exit: 1
diagnostics:
  - {code: E107, line: 21, col: 75}
