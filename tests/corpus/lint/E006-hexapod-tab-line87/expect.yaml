# hexapod with: tab-line87
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 87, col: 1}
