# hexapod with: when-unbalanced
intent: E107
exit: 1
diagnostics:
  - {code: E107, line: 98, col: 93}
