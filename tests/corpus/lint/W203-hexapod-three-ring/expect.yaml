# hexapod with: three-ring
intent: W203
exit: 1
diagnostics:
  - {code: W203, line: 100, col: 5}
