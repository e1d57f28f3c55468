# mini with: stride-kg
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 9, col: 13}
