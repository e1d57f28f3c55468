# hexapod with: for-number
intent: E101
exit: 1
diagnostics:
  - {code: E108, line: 98, col: 22}
  - {code: E108, line: 98, col: 44}
  - {code: E101, line: 98, col: 69}
