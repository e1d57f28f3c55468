# hexapod with: self-pair
intent: E205
exit: 1
diagnostics:
  - {code: E205, line: 17, col: 15}
