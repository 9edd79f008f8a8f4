"""Real-time propulsion plug-in for JSBSim (method: SAE AIR4548B)."""

import time as _time

__version__ = "0.1.0"
STARTED = _time.perf_counter()     # when the package was first imported: a command's start
