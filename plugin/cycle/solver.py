"""Damped Newton solver for the steady-state initializations (not used on the real-time path)."""

from __future__ import annotations

from typing import Callable

import numpy as np

OFF_MAP = (ValueError, ZeroDivisionError, OverflowError, TypeError)


def newton(fun: Callable[[np.ndarray], np.ndarray], z0, tol: float, *, accept: float,
           admissible: Callable[[np.ndarray], bool] | None = None, max_iter: int = 60,
           free_steps: int = 3) -> np.ndarray:
    """Solve fun(z) = 0 from z0: forward-difference Jacobian, steps halved until the 2-norm of
    the residual falls, and up to free_steps undamped (non-monotone) steps where no halving helps
    (a kink of a piecewise-linear map). fun raises one of OFF_MAP, or returns non-finite values,
    at a point off its maps. Returns z with max|fun(z)| < tol, or < accept when iterations run
    out; raises RuntimeError otherwise."""
    z = np.array(z0, dtype=float)
    try:
        r = fun(z)
    except OFF_MAP:
        raise RuntimeError("initial guess off the maps") from None
    for _ in range(max_iter):
        norm = float(np.max(np.abs(r)))
        if norm < tol:
            return z
        n = len(z)
        jac = np.empty((n, n))
        for j in range(n):
            h = 1e-7 * max(abs(z[j]), 1e-3)
            zp = z.copy()
            zp[j] += h
            jac[:, j] = (fun(zp) - r) / h
        try:
            dz = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            break
        r2 = float(r @ r)
        step, best = 1.0, None
        for _ in range(20):
            zn = z + step * dz
            rn = None
            if admissible is None or admissible(zn):
                try:
                    rn = fun(zn)
                except OFF_MAP:
                    rn = None
            if rn is not None and np.all(np.isfinite(rn)):
                if step == 1.0:
                    best = (zn, rn)
                if float(rn @ rn) < r2:
                    best = (zn, rn)
                    break
            step *= 0.5
        else:
            if best is None or free_steps == 0:
                break
            free_steps -= 1
        z, r = best
    norm = float(np.max(np.abs(r)))
    if norm < accept:
        return z
    raise RuntimeError(f"steady state not converged (residual {norm:.3g})")
