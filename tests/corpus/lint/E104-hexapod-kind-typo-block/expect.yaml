# hexapod with: kind-typo-block
intent: E104
exit: 1
diagnostics:
  - {code: E104, line: 84, col: 11}
  - {code: E108, line: 124, col: 60}
