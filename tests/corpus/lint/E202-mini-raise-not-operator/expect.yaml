# mini with: raise-not-operator
intent: E202
exit: 1
diagnostics:
  - {code: E202, line: 19, col: 3}
