"""Value types exchanged between the engine models and their hosts."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class EngineInputs:
    """Everything an engine model needs from outside for one step.

    lever: engine-native power lever (gexx: PLA, a corrected-speed demand in %, 70..100).
    p2_psia, t2_degR: engine-face total pressure and temperature; pamb_psia: nozzle back pressure.
    v0_ft_s: flight speed (ram drag). bleed_frac: customer bleed as a fraction of compressor flow.
    offtake_hp: shaft power taken from the (HP) spool for accessories (generators, pumps).
    starter, ignition: switches (starter: open the start valve; it closes by itself at cut-out).
    cutoff: fuel lever at cutoff (no fuel). start_air_psia: start-air duct pressure (APU, ground
    cart or cross-bleed); None: the start system's normal supply.
    """

    lever: float
    p2_psia: float
    t2_degR: float
    pamb_psia: float
    v0_ft_s: float = 0.0
    bleed_frac: float = 0.0
    offtake_hp: float = 0.0
    starter: bool = False
    ignition: bool = False
    cutoff: bool = False
    start_air_psia: float | None = None


def limit(msgs: list[str], name: str, v: float, lo: float, hi: float, unit: str = "") -> float:
    """v held inside [lo, hi]; a message naming the limit is added when it is not."""
    if v < lo:
        msgs.append(f"{name} = {v:g}{unit} is below the minimum {lo:g}{unit}; set to {lo:g}")
        return lo
    if v > hi:
        msgs.append(f"{name} = {v:g}{unit} exceeds the maximum {hi:g}{unit}; set to {hi:g}")
        return hi
    return v
