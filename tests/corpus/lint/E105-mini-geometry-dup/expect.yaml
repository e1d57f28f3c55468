# mini with: geometry-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 12, col: 5}
