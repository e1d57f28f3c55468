# mini with: default-seconds
intent: E111
exit: 1
diagnostics:
  - {code: E111, line: 18, col: 30}
