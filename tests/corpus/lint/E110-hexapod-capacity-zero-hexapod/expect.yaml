# hexapod with: capacity-zero-hexapod
intent: E110
exit: 1
diagnostics:
  - {code: E110, line: 35, col: 22}
