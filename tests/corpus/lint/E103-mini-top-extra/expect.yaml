# mini with: top-extra
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 2, col: 1}
