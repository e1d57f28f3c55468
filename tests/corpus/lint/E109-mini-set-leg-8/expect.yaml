# mini with: set-leg-8
intent: E109
exit: 1
diagnostics:
  - {code: E109, line: 6, col: 16}
