# mini with: raise-to-leg-9
intent: E201
exit: 1
diagnostics:
  - {code: E202, line: 16, col: 3}
  - {code: W204, line: 19, col: 3}
  - {code: E201, line: 22, col: 29}
  - {code: E201, line: 22, col: 29}
  - {code: E201, line: 22, col: 29}
  - {code: E201, line: 22, col: 29}
  - {code: E201, line: 22, col: 29}
  - {code: E201, line: 22, col: 29}
