# The field's tempered Caputo derivative by Oustaloup's filter, default band [1e-3, 1e3] rad/s, 11 pairs
/**:
  ros__parameters:
    field:
      history: oustaloup
