# mini with: inv-flying
intent: E108
exit: 1
diagnostics:
  - {code: E108, line: 26, col: 46}
