# mini with: support-alone
intent: W204
exit: 1
diagnostics:
  - {code: W204, line: 15, col: 3}
