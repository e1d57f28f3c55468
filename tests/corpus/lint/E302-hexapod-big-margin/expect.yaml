# hexapod with: big-margin
intent: E302
exit: 1
diagnostics:
  - {code: E302, line: 132, col: 14}
  - {code: E302, line: 132, col: 19}
  - {code: E302, line: 132, col: 24}
  - {code: E302, line: 132, col: 29}
  - {code: E302, line: 132, col: 34}
  - {code: E302, line: 132, col: 39}
  - {code: E302, line: 135, col: 14}
  - {code: E302, line: 135, col: 22}
  - {code: E302, line: 135, col: 30}
  - {code: E302, line: 138, col: 14}
  - {code: E302, line: 138, col: 25}
