# hexapod with: tab-line32
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 32, col: 1}
