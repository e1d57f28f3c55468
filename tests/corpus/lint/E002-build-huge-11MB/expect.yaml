# built at test time: huge-11MB
intent: E002
exit: 2
build: {kind: "huge", bytes: 11000000}
diagnostics:
  - {code: E002, line: 0, col: 0}
