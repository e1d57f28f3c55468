# mini with: exhibited-by-list
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 19, col: 30}
  - {code: E101, line: 19, col: 30}
