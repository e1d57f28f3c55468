# mini with: from-plain-unknown
intent: E104
exit: 1
diagnostics:
  - {code: E104, line: 21, col: 12}
