# hexapod with: four-ring
intent: W203
exit: 1
diagnostics:
  - {code: W203, line: 101, col: 5}
