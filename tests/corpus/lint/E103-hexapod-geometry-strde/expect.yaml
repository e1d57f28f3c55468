# hexapod with: geometry-strde
intent: E103
exit: 1
diagnostics:
  - {code: E102, line: 23, col: 5}
  - {code: E103, line: 28, col: 5}
