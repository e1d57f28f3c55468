# built at test time: huge-300k-limit-100k
intent: E002
exit: 2
args: ["--max-size", "100k"]
build: {kind: "huge", bytes: 300000}
diagnostics:
  - {code: E002, line: 0, col: 0}
