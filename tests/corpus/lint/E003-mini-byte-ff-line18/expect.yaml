# mini with: byte-ff-line18
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 18, col: 1}
