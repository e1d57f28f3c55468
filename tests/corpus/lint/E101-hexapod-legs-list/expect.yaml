# hexapod with: legs-list
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 15, col: 9}
