"""Flow scaling: install a validated engine at another size.

A copy scaled by the flow factor k keeps every map in corrected terms; mass flows, areas, thrust,
fuel flow, power and the accessory load scale with k, and pressure losses written as c * W^2 keep
their value by dividing c by k^2 (areas grow with k). Rotational speeds are kept in rpm, so percent
speeds read the same. Rotor inertia and hot-section metal heat capacity scale as k^mass_exponent
(default 1.5: geometric similarity, lengths growing as sqrt(k), mass as k^1.5, rotor kinetic energy
at constant tip speed as k^1.5), so spool and heat-soak time constants grow as k^(mass_exponent-1)
= sqrt(k), as they do between a small and a large engine. The station-7 volume and its
area-to-length ratio scale with k, which keeps the (numerical, enlarged) volume dynamics unchanged.
The compressor's Reynolds-number index is not rescaled with size (a documented simplification).
"""

from __future__ import annotations

from dataclasses import replace

from .config import ConfigError
from .cycle.turbojet import GexxParams, Scaling
from .interfaces import engine_inputs
from .units import P_SL_PSIA, T_SL_DEGR


def sls_max_thrust_lbf(model) -> float:
    """Net thrust at sea-level static, ISA, lever at its maximum."""
    _, hi = model.lever_range
    _, out = model.initial_state(engine_inputs(hi, P_SL_PSIA, T_SL_DEGR, P_SL_PSIA))
    return out.thrust_lbf


def scale_engine(base, *, name: str, flow_factor: float | None, rated_thrust_lbf: float | None,
                 mass_exponent: float, base_name: str):
    """A new model of the same kind as base, k times its flow (k given, or from a rated thrust)."""
    p = base.p
    if not isinstance(p, GexxParams):
        raise ConfigError(f"{name}: flow scaling is available for GEXX-type engines; "
                          f"'{base_name}' ({base.kind}) is sized from its own design data instead")
    if p.scaling.flow_factor != 1.0:
        raise ConfigError(f"{name}: base engine '{base_name}' is itself scaled; scale the original")
    if flow_factor is None:
        flow_factor = rated_thrust_lbf / sls_max_thrust_lbf(base)
    params = replace(p, name=name, control=p.control.scaled(flow_factor),
                     scaling=Scaling(flow_factor=flow_factor, mass_exponent=mass_exponent,
                                     base_engine=base_name,
                                     mass_factor=flow_factor ** mass_exponent))
    return type(base)(params)
