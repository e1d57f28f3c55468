# hexapod with: no-behaviors-key
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 6, col: 1}
  - {code: E103, line: 38, col: 1}
  - {code: E104, line: 98, col: 13}
  - {code: E104, line: 98, col: 32}
  - {code: E104, line: 104, col: 13}
  - {code: E104, line: 104, col: 35}
  - {code: E104, line: 105, col: 12}
  - {code: E104, line: 105, col: 29}
  - {code: E104, line: 107, col: 13}
  - {code: E104, line: 107, col: 32}
  - {code: E104, line: 109, col: 13}
  - {code: E104, line: 109, col: 31}
  - {code: E104, line: 111, col: 12}
  - {code: E104, line: 111, col: 26}
  - {code: E104, line: 112, col: 12}
  - {code: E104, line: 112, col: 26}
  - {code: E104, line: 116, col: 12}
  - {code: E104, line: 116, col: 29}
  - {code: E104, line: 118, col: 12}
  - {code: E104, line: 118, col: 28}
  - {code: E104, line: 119, col: 12}
  - {code: E104, line: 119, col: 28}
  - {code: E104, line: 121, col: 12}
  - {code: E104, line: 121, col: 28}
  - {code: E104, line: 123, col: 12}
  - {code: E104, line: 123, col: 27}
  - {code: E104, line: 126, col: 12}
  - {code: E104, line: 126, col: 29}
  - {code: E104, line: 127, col: 12}
  - {code: E104, line: 127, col: 28}
  - {code: E108, line: 147, col: 20}
  - {code: E108, line: 147, col: 44}
