# mini with: doc-y
intent: W106
exit: 1
diagnostics:
  - {code: W106, line: 3, col: 6}
