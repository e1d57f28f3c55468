# hexapod with: capacity-word
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 35, col: 22}
