# Both realisations on Oustaloup's filters (the paper's platform), default bands and orders
/**:
  ros__parameters:
    field:
      history: oustaloup
    control:
      integral_method: oustaloup
