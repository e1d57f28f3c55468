# mini with: gait-scalar
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 24, col: 11}
