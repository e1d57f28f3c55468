# hexapod with: stride-furlongs
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 28, col: 13}
