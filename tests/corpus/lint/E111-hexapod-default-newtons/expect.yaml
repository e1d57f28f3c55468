# hexapod with: default-newtons
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 45, col: 32}
