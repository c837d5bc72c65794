# The FOPI integrals by Oustaloup's filters over a narrow band, [1e-2, 1e2] rad/s, 8 pairs
/**:
  ros__parameters:
    control:
      integral_method: oustaloup
      oustaloup_band: [0.01, 100.0]
      oustaloup_order: 8
