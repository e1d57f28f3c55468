# hexapod with: short-leg
intent: E305
exit: 1
diagnostics:
  - {code: E305, line: 28, col: 13}
