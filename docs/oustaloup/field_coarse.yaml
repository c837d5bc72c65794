# The field on Oustaloup's filter, [1e-3, 1e3] rad/s with 5 pairs (under one a decade)
/**:
  ros__parameters:
    field:
      history: oustaloup
      oustaloup_order: 5
