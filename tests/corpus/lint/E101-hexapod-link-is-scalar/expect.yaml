# hexapod with: link-is-scalar
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 97, col: 5}
