# hexapod with: flow-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 98, col: 64}
