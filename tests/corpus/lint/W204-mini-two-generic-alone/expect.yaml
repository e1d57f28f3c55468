# mini with: two-generic-alone
intent: W204
exit: 1
diagnostics:
  - {code: W204, line: 15, col: 3}
  - {code: W204, line: 16, col: 3}
