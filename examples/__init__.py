"""Examples of what a fodiff user adds without editing fodiff (the repository root on
``PYTHONPATH`` makes them importable as ``examples.<module>``)."""
