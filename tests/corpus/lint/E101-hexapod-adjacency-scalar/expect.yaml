# hexapod with: adjacency-scalar
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 17, col: 14}
