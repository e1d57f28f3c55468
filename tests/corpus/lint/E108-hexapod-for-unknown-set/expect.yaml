# hexapod with: for-unknown-set
intent: E108
exit: 1
diagnostics:
  - {code: E108, line: 98, col: 75}
