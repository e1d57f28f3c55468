# mini with: inv-lambda
intent: E107
exit: 1
diagnostics:
  - {code: E107, line: 26, col: 46}
