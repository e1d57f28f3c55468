# hexapod with: front-pair
intent: E301
exit: 1
diagnostics:
  - {code: E301, line: 131, col: 11}
  - {code: E302, line: 131, col: 11}
