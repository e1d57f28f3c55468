# built at test time: huge-2MB-limit-1MB
intent: E002
exit: 2
args: ["--max-size", "1MB"]
build: {kind: "huge", bytes: 2000000}
diagnostics:
  - {code: E002, line: 0, col: 0}
