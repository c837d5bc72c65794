"""The ROS glue the fodiff nodes share: the graph's names, QoS, parameters, conversions, transport.

See docs/architecture.md for what each module is for and what may import it.
"""
