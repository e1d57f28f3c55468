# hexapod with: tab-line9
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 9, col: 1}
