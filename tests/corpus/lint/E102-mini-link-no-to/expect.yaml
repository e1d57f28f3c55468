# mini with: link-no-to
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 21, col: 5}
