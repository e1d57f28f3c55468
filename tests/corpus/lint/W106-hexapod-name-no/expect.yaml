# hexapod with: name-no
intent: W106
exit: 1
diagnostics:
  - {code: W106, line: 7, col: 7}
