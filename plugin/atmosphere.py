"""Standard atmosphere (ISA / US 1976 to 104,987 ft) and ram recovery -> engine-face conditions."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .jit import kernel
from .units import G_LBM_FT_PER_LBF_S2, GAMMA_AIR, P_SL_PSIA, R_AIR_FT_LBF_PER_LBM_DEGR, T_SL_DEGR

# Layer base altitudes (ft, geopotential), base temperatures (degR), lapse rates (degR/ft)
_TROPOPAUSE_FT = 36089.24
_STRATO2_FT = 65616.80
_TOP_FT = 104986.88
_LAPSE_TROPO = 0.00356616
_T_TROPOPAUSE = 389.97
_LAPSE_STRATO2 = -0.00054864
_EXP_TROPO = 5.25588           # g0 / (R * lapse)
_P_TROPOPAUSE = 3.28246        # psia
_SCALE_ISO_FT = 20805.8        # R * T / g0 in the isothermal layer
_P_STRATO2 = 0.794070          # psia
_EXP_STRATO2 = -34.1632


@dataclass(frozen=True, slots=True)
class FlightCondition:
    alt_ft: float
    mach: float
    disa_degR: float
    pamb_psia: float
    tamb_degR: float
    p2_psia: float
    t2_degR: float
    v0_ft_s: float


def isa(alt_ft: float, disa_degR: float = 0.0) -> tuple[float, float]:
    """Static pressure (psia) and temperature (degR) at a pressure altitude, ISA + disa."""
    if not (-2000.0 <= alt_ft <= _TOP_FT):
        raise ValueError(f"altitude {alt_ft:g} ft is outside the standard atmosphere "
                         f"(-2000 to {_TOP_FT:.0f} ft)")
    if alt_ft <= _TROPOPAUSE_FT:
        t = T_SL_DEGR - _LAPSE_TROPO * alt_ft
        p = P_SL_PSIA * (t / T_SL_DEGR) ** _EXP_TROPO
    elif alt_ft <= _STRATO2_FT:
        t = _T_TROPOPAUSE
        p = _P_TROPOPAUSE * math.exp(-(alt_ft - _TROPOPAUSE_FT) / _SCALE_ISO_FT)
    else:
        t = _T_TROPOPAUSE - _LAPSE_STRATO2 * (alt_ft - _STRATO2_FT)
        p = _P_STRATO2 * (t / _T_TROPOPAUSE) ** _EXP_STRATO2
    return p, t + disa_degR


@kernel
def pressure_altitude_ft(pamb_psia: float) -> float:
    """The pressure altitude (ft) of a static pressure: isa()'s inverse in the troposphere and
    the isothermal layer above it (clamped to -2,000 and 65,617 ft)."""
    if pamb_psia >= _P_TROPOPAUSE:
        r = min(pamb_psia / P_SL_PSIA, 1.0764)
        return (T_SL_DEGR - T_SL_DEGR * r ** (1.0 / _EXP_TROPO)) / _LAPSE_TROPO
    if pamb_psia <= _P_STRATO2:
        return _STRATO2_FT
    return _TROPOPAUSE_FT - _SCALE_ISO_FT * math.log(pamb_psia / _P_TROPOPAUSE)


def ram_recovery_mil_e_5008b(mach: float) -> float:
    """Inlet total-pressure recovery of MIL-E-5008B: 1 subsonic, 1 - 0.075 (M-1)^1.35 above."""
    return 1.0 if mach <= 1.0 else 1.0 - 0.075 * (mach - 1.0) ** 1.35


def engine_face(pamb_psia: float, tamb_degR: float, mach: float,
                inlet_recovery: float = 1.0) -> tuple[float, float]:
    """Engine-face total pressure (psia) and temperature (degR) from ambient and Mach."""
    f = 1.0 + 0.5 * (GAMMA_AIR - 1.0) * mach * mach
    p2 = pamb_psia * f ** (GAMMA_AIR / (GAMMA_AIR - 1.0)) * ram_recovery_mil_e_5008b(mach) \
        * inlet_recovery
    return p2, tamb_degR * f


def flight_condition(alt_ft: float, mach: float, disa_degR: float = 0.0,
                     inlet_recovery: float = 1.0) -> FlightCondition:
    """Ambient and engine-face (station 2) conditions for altitude, Mach and ISA deviation."""
    if not (0.0 <= mach <= 3.0):
        raise ValueError(f"Mach {mach:g} is outside 0 to 3")
    pamb, tamb = isa(alt_ft, disa_degR)
    if tamb <= 0.0:
        raise ValueError(f"ISA deviation {disa_degR:g} degR gives a non-positive temperature")
    p2, t2 = engine_face(pamb, tamb, mach, inlet_recovery)
    v0 = mach * math.sqrt(GAMMA_AIR * G_LBM_FT_PER_LBF_S2 * R_AIR_FT_LBF_PER_LBM_DEGR * tamb)
    return FlightCondition(alt_ft, mach, disa_degR, pamb, tamb, p2, t2, v0)
