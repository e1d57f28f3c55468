# hexapod with: two-cycle
intent: W203
exit: 1
diagnostics:
  - {code: W203, line: 99, col: 5}
