# hexapod with: version-string
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 6, col: 10}
