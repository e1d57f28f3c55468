# hexapod with: geometry-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 31, col: 5}
