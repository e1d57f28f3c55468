# mini with: four-ring
intent: W203
exit: 1
diagnostics:
  - {code: W203, line: 25, col: 5}
