# mini with: link-knd
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 21, col: 82}
