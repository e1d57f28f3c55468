# mini with: capacity-zero
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 3, col: 22}
