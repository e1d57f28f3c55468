# hexapod with: gait-group-scalar
intent: E101
exit: 1
diagnostics:
  - {code: E303, line: 137, col: 3}
  - {code: W304, line: 138, col: 14}
  - {code: E101, line: 138, col: 25}
