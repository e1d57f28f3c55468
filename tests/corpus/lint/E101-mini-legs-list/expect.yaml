# mini with: legs-list
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 4, col: 9}
