# hexapod with: free-contact-range-5
intent: W207
exit: 1
diagnostics:
  - {code: W206, line: 49, col: 3}
  - {code: W207, line: 98, col: 70}
