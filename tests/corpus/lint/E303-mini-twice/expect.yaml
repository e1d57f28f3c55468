# mini with: twice
intent: E303
exit: 1
diagnostics:
  - {code: E303, line: 24, col: 3}
  - {code: W304, line: 24, col: 12}
