"""Trim for level flight at an airborne initial condition, done by the plug-in.

JSBSim's own trim moves throttles only through JSBSim engines; here the engines are the plug-in's.
Unknowns: angle of attack (pitch attitude = alpha in level flight), pitch trim and the thrust of
each engine; residuals: body accelerations udot, wdot and pitch acceleration qdot, evaluated by
JSBSim's initial-condition run. Then the throttle that gives that thrust is found on the engine
model's steady states, and the engines start there.
"""

from __future__ import annotations

import numpy as np

from .interfaces import Controls


# the throttle's steady thrust within this of the trim's (the trim itself holds the body
# accelerations to 1e-3 ft/s^2: some 5 lbf per engine on a 747)
THRUST_TOLERANCE_LBF = 0.1


class TrimError(RuntimeError):
    pass


def _residual(bridge, alpha_deg: float, trim_norm: float, thrust_lbf: float) -> np.ndarray:
    bridge.set_trim_state(alpha_deg, trim_norm, thrust_lbf)
    bridge.run_ic()
    return np.array(bridge.body_accelerations())


def trim_level(bridge, thrust_guess_lbf: float) -> tuple[float, float, float]:
    """(alpha deg, pitch trim norm, thrust per engine lbf) for level unaccelerated flight."""
    z = np.array([3.0, 0.0, thrust_guess_lbf])
    scale = np.array([1.0, 0.1, 1000.0])
    for _ in range(30):
        r = _residual(bridge, *z)
        if np.max(np.abs(r * np.array([1.0, 1.0, 100.0]))) < 1e-3:
            return float(z[0]), float(z[1]), float(z[2])
        jac = np.empty((3, 3))
        for j in range(3):
            zp = z.copy()
            zp[j] += 1e-3 * scale[j]
            jac[:, j] = (_residual(bridge, *zp) - r) / (1e-3 * scale[j])
        dz = np.linalg.solve(jac, -r)
        z = z + dz
        if not (-5.0 < z[0] < 15.0 and -1.0 < z[1] < 1.0 and z[2] > 0.0):
            break
    raise TrimError("no level-flight trim at this initial condition "
                    f"(alpha {z[0]:.1f} deg, pitch trim {z[1]:.2f}, thrust {z[2]:.0f} lbf)")


def throttle_for_thrust(prop, i: int, amb, thrust_lbf: float) -> float:
    """Throttle whose steady state gives engine i thrust_lbf in the ambient condition amb."""
    m = prop.engine(i)
    fc = prop._flight(amb)[i]

    def thrust(thr: float) -> float:
        return m.initial_state(prop._inputs(i, m, fc, Controls(thr), True))[1].thrust_lbf

    lo, hi = 0.0, 1.0
    f_lo, f_hi = thrust(lo) - thrust_lbf, thrust(hi) - thrust_lbf
    if not f_lo <= 0.0 <= f_hi:
        raise TrimError(f"level flight needs {thrust_lbf:.0f} lbf per engine, outside the "
                        "engines' idle-to-maximum range here")
    # Illinois (regula falsi kept bracketing): thrust rises monotonically with the throttle, so
    # the root stays between lo and hi; a handful of steady states instead of bisection's 24
    x, side = lo if f_lo == 0.0 else hi, 0
    for _ in range(40):
        if f_lo == 0.0 or f_hi == 0.0 or hi - lo < 1e-7:
            break
        x = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        f = thrust(x) - thrust_lbf
        if abs(f) < THRUST_TOLERANCE_LBF:
            break
        if f < 0.0:
            lo, f_lo = x, f
            if side < 0:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = x, f
            if side > 0:
                f_lo *= 0.5
            side = 1
    return x


def trim_for_level_flight(bridge, prop, thrust_guess_lbf: float = 15000.0) -> None:
    """Trim at the (airborne) initial condition and set the throttles that hold it. The
    autopilot is held off during the trim's evaluations (its outputs held), then engaged as the
    script asked: the trim does not depend on it."""
    if bridge.h_agl_ft() < 50.0:
        raise TrimError("the initial condition is on the ground; trim is for flight")
    with bridge.autopilot_held_off():
        alpha, trim, thrust = trim_level(bridge, thrust_guess_lbf)
        amb = bridge.ambient()
        throttles = [throttle_for_thrust(prop, i, amb, thrust) for i in range(prop.n)]
    for i, thr in enumerate(throttles):
        bridge.set_throttle(i, thr)
