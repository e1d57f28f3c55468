# mini with: hips-count
intent: E305
exit: 1
diagnostics:
  - {code: E305, line: 12, col: 11}
