# The field on Oustaloup's filter over a narrow band, [1e-2, 1e2] rad/s, 8 pairs
/**:
  ros__parameters:
    field:
      history: oustaloup
      oustaloup_band: [0.01, 100.0]
      oustaloup_order: 8
