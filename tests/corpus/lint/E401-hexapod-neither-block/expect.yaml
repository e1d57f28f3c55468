# hexapod with: neither-block
intent: E401
exit: 1
diagnostics:
  - {code: E401, line: 142, col: 5}
