# mini with: kind-excite
intent: E112
exit: 1
diagnostics:
  - {code: E112, line: 21, col: 55}
