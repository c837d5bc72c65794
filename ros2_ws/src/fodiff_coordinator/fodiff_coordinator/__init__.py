"""fodiff coordinator node: Voronoi coverage of the sensors among the robots."""
