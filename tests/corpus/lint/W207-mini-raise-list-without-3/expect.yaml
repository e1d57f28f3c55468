# mini with: raise-list-without-3
intent: W207
exit: 1
diagnostics:
  - {code: E202, line: 16, col: 3}
  - {code: W207, line: 22, col: 64}
