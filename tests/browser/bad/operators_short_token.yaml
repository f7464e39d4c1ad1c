# A malformed operators file for panel_bad_operators: bob's token is 5 bytes (16 at least).
operators:
  alice: {token: alice-token-0123456789}
  bob: {token: short}
