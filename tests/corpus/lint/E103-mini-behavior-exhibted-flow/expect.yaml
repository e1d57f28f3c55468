# mini with: behavior-exhibted-flow
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 19, col: 16}
