# mini with: short-leg
intent: E305
exit: 1
diagnostics:
  - {code: E305, line: 9, col: 13}
