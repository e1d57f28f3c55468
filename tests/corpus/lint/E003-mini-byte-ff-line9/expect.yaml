# mini with: byte-ff-line9
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 9, col: 1}
