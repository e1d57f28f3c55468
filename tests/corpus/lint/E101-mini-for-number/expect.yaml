# mini with: for-number
intent: E101
exit: 1
diagnostics:
  - {code: E108, line: 21, col: 22}
  - {code: E108, line: 21, col: 44}
  - {code: E101, line: 21, col: 69}
