# hexapod with: free-contact-one-leg
intent: W206
exit: 1
diagnostics:
  - {code: W206, line: 49, col: 3}
