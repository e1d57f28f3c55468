# mini with: kind-typo
intent: E104
exit: 1
diagnostics:
  - {code: E104, line: 19, col: 22}
  - {code: E108, line: 22, col: 83}
