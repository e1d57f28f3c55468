# hexapod with: behavior-exhibted
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 79, col: 5}
