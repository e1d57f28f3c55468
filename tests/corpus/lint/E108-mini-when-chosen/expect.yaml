# mini with: when-chosen
intent: E108
exit: 1
diagnostics:
  - {code: E108, line: 21, col: 89}
