# hexapod with: gait-scalar
intent: E101
exit: 1
diagnostics:
  - {code: E104, line: 81, col: 7}
  - {code: E101, line: 138, col: 13}
