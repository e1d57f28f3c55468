# hexapod with: default-seconds-hexapod
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 52, col: 30}
