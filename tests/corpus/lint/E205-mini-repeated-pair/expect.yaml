# mini with: repeated-pair
intent: E205
exit: 1
diagnostics:
  - {code: E205, line: 5, col: 71}
