# mini with: from-typo
intent: E104
exit: 1
diagnostics:
  - {code: E104, line: 21, col: 13}
