# hexapod with: version-2
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 6, col: 10}
