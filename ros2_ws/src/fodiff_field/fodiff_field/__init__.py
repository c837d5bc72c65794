"""fodiff field node: integrates the tempered anomalous diffusion PDE and owns simulated time."""
