# mini with: dup-invariant
intent: E113
exit: 1
diagnostics:
  - {code: E113, line: 27, col: 12}
