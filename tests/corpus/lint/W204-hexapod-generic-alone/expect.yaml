# hexapod with: generic-alone
intent: W204
exit: 1
diagnostics:
  - {code: W204, line: 39, col: 3}
