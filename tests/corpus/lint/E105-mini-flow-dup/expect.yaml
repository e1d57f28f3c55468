# mini with: flow-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 21, col: 64}
