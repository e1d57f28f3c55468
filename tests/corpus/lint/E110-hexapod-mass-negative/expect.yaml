# hexapod with: mass-negative
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 30, col: 11}
