# mini with: from-leg-6
intent: E201
exit: 1
diagnostics:
  - {code: W206, line: 16, col: 3}
  - {code: E201, line: 21, col: 13}
