# mini with: gait-group-scalar
intent: E101
exit: 1
diagnostics:
  - {code: E303, line: 24, col: 3}
  - {code: W304, line: 24, col: 12}
  - {code: E101, line: 24, col: 23}
