# mini with: heavy-off-cog
intent: E302
exit: 1
diagnostics:
  - {code: E302, line: 25, col: 12}
  - {code: E302, line: 25, col: 23}
