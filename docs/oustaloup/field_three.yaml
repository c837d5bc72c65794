# The field on a coarse Oustaloup filter, [1e-2, 1e3] rad/s, 3 pairs
/**:
  ros__parameters:
    field:
      history: oustaloup
      oustaloup_band: [0.01, 1000.0]
      oustaloup_order: 3
