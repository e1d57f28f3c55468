# hexapod with: support-not-operator
intent: E202
exit: 1
diagnostics:
  - {code: E202, line: 74, col: 3}
