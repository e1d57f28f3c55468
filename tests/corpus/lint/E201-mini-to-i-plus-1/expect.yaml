# mini with: to-i-plus-1
intent: E201
exit: 1
diagnostics:
  - {code: W206, line: 16, col: 3}
  - {code: E201, line: 21, col: 32}
