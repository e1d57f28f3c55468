# hexapod with: tab-line62
intent: E006
exit: 2
diagnostics:
  - {code: E006, line: 62, col: 1}
