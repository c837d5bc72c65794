# The field on Oustaloup's filter over a wide band, [1e-5, 1e5] rad/s, 40 pairs
/**:
  ros__parameters:
    field:
      history: oustaloup
      oustaloup_band: [1.0e-05, 100000.0]
      oustaloup_order: 40
