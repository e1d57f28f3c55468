# hexapod with: to-i-minus-1
intent: E201
exit: 1
diagnostics:
  - {code: W206, line: 49, col: 3}
  - {code: E201, line: 98, col: 32}
