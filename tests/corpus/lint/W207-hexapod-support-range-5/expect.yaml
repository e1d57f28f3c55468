# hexapod with: support-range-5
intent: W207
exit: 1
diagnostics:
  - {code: W207, line: 111, col: 61}
