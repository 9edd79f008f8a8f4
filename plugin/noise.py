"""Deterministic noise for malfunctions (garbage sensors, fuel-flow fluctuation, intermittent
contacts): a pure counter-based hash, so the same flight gives the same trace and a state never
carries a generator. splitmix64 (Steele, Lea, Flood 2014) of (seed, k)."""

from __future__ import annotations

import math

MASK64 = (1 << 64) - 1


def _mix(z: int) -> int:
    z = (z + 0x9E3779B97F4A7C15) & MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    return z ^ (z >> 31)


def uniform(seed: int, k: int) -> float:
    """A number in [0, 1) that depends only on (seed, k)."""
    return (_mix(_mix(seed & MASK64) ^ (k & MASK64)) >> 11) * (1.0 / (1 << 53))


def signed(seed: int, k: int) -> float:
    """A number in [-1, 1) that depends only on (seed, k)."""
    return 2.0 * uniform(seed, k) - 1.0


def smooth(seed: int, t_s: float, period_s: float) -> float:
    """Band-limited noise in [-1, 1]: cosine interpolation between values drawn every period_s
    (fuel-flow fluctuation, a drifting metering valve)."""
    x = t_s / period_s
    k = math.floor(x)
    f = 0.5 - 0.5 * math.cos(math.pi * (x - k))
    a, b = signed(seed, k), signed(seed, k + 1)
    return a + (b - a) * f
