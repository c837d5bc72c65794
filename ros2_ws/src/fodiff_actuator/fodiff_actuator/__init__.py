"""fodiff actuator node: one robot's FOPI motion and spray control."""
