# mini with: robot-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 5, col: 3}
