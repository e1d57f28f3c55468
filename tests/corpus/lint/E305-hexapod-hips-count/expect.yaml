# hexapod with: hips-count
intent: E305
exit: 1
diagnostics:
  - {code: E305, line: 32, col: 11}
