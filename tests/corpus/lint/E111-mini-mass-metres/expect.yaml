# mini with: mass-metres
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 11, col: 11}
