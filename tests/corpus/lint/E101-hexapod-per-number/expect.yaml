# hexapod with: per-number
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 56, col: 10}
  - {code: E101, line: 56, col: 10}
