# hexapod with: param-unit-unknown
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 52, col: 30}
  - {code: E111, line: 52, col: 44}
