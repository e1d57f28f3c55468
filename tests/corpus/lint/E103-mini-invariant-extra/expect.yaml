# mini with: invariant-extra
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 26, col: 68}
