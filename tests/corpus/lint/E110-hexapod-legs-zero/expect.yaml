# hexapod with: legs-zero
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 15, col: 9}
