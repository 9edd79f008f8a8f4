"""Curve lookups with the seed's semantics (AIR4548B 6.5 and Appendix A).

- ``fct``: equally spaced, clamped at both ends, no extrapolation (GEXX FCT).
- ``segment``: equally spaced, index clamped to the table but the fraction not, so it extrapolates
  linearly beyond the ends (the inline lookups of CMP2X).
- ``crvx1_*``: unequally spaced, clamped, with a remembered index that moves at most one interval
  per call after the first, binary-searched, call (GEXX CRVX1).

All but fct are kernels (plugin/jit.py): the component maps read them compiled, over tuples or
slices of their packed arrays. fct is the interpreter's (the control's schedules); fct_k is the
same function compiled.
"""

from __future__ import annotations

from .jit import kernel


def fct(x: float, x0: float, dx: float, ys: tuple[float, ...]) -> float:
    """Equally spaced curve y(x0 + k*dx), k = 0..n-1, clamped (GEXX FCT)."""
    if x > x0:
        pos = (x - x0) / dx
        n = len(ys)
        if pos + 1.0 < n:
            i = int(pos)
            return ys[i] + (pos - i) * (ys[i + 1] - ys[i])
        return ys[n - 1]
    return ys[0]


fct_k = kernel(fct)


@kernel
def segment(x: float, x0: float, inv_dx: float, n: int) -> tuple[int, float]:
    """Interval index (clamped to 0..n-2) and unclamped fraction for an equally spaced table."""
    pos = (x - x0) * inv_dx
    i = int(pos)
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    return i, pos - i


@kernel
def crvx1_search(xs: tuple[float, ...], x: float) -> int:
    """Interval index of x (already clamped) by the seed's bisection (CRVX1, LSWTCH true)."""
    lo, hi, prev = 1, len(xs), 1          # 1-based, as the listing
    while hi > 0:                         # always (a bounded loop for the compiler)
        mid = (lo + hi) // 2
        if mid == prev:
            return mid - 1
        prev = mid
        if xs[mid - 1] < x:
            lo = mid
        else:
            hi = mid
    return 0


@kernel
def crvx1_step(xs: tuple[float, ...], x: float, i: int) -> int:
    """Remembered-index update: one interval at most per call (CRVX1, LSWTCH false)."""
    if xs[i + 1] < x:
        return i + 1
    if xs[i] > x:
        return i - 1
    return i


@kernel
def crvx1_value(xs: tuple[float, ...], ys: tuple[float, ...], x: float, i: int) -> float:
    """Linear value on interval i, in the listing's order of operations."""
    d = xs[i] - xs[i + 1]
    return ys[i] + (x - xs[i]) * (ys[i] - ys[i + 1]) / d
