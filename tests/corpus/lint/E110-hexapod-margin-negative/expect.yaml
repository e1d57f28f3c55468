# hexapod with: margin-negative
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 32, col: 17}
