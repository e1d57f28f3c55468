# mini with: no-behaviors-key
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 1, col: 1}
  - {code: E103, line: 14, col: 1}
  - {code: E104, line: 21, col: 13}
  - {code: E104, line: 21, col: 32}
  - {code: E104, line: 22, col: 12}
  - {code: E104, line: 22, col: 29}
