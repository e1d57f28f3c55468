# hexapod with: to-unknown
intent: E104
exit: 1
diagnostics:
  - {code: E104, line: 98, col: 32}
