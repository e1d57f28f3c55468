# mini with: invariant-no-name
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 26, col: 5}
