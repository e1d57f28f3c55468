# hexapod with: raise-list-without-3
intent: W207
exit: 1
diagnostics:
  - {code: E202, line: 49, col: 3}
  - {code: W207, line: 116, col: 64}
