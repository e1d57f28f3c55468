# mini with: contact-not-operator
intent: E202
exit: 1
diagnostics:
  - {code: E202, line: 15, col: 3}
