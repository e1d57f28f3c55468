# hexapod with: top-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 7, col: 1}
