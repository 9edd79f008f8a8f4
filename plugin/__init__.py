"""Real-time propulsion plug-in for JSBSim (method: SAE AIR4548B)."""

__version__ = "0.1.0"
