# hexapod with: tab-line132
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 132, col: 1}
