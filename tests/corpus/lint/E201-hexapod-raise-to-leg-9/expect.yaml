# hexapod with: raise-to-leg-9
intent: E201
exit: 1
diagnostics:
  - {code: E202, line: 49, col: 3}
  - {code: E201, line: 116, col: 29}
  - {code: E201, line: 116, col: 29}
  - {code: E201, line: 116, col: 29}
  - {code: E201, line: 116, col: 29}
  - {code: E201, line: 116, col: 29}
  - {code: E201, line: 116, col: 29}
