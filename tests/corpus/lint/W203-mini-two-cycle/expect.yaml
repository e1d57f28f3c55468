# mini with: two-cycle
intent: W203
exit: 1
diagnostics:
  - {code: W203, line: 23, col: 5}
