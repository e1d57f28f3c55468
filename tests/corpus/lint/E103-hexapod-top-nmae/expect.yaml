# hexapod with: top-nmae
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 7, col: 1}
