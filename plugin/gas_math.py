"""Small numeric helpers shared by the cycle components."""

from __future__ import annotations


def cubic(c: tuple[float, ...], x: float) -> float:
    """c0 + c1 x + c2 x^2 + c3 x^3 by Horner's rule (the listing's order)."""
    return ((c[3] * x + c[2]) * x + c[1]) * x + c[0]
