# hexapod with: tread-seconds
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 27, col: 12}
