# hexapod with: default-over
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 52, col: 30}
