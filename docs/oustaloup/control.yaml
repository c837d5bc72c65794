# The FOPI integrals by Oustaloup's filters, default band [1e-3, 5e2] rad/s, 11 pairs
/**:
  ros__parameters:
    control:
      integral_method: oustaloup
