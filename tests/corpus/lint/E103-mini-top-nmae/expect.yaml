# mini with: top-nmae
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 2, col: 1}
