"""aircraft/<AC>/installation.toml: which engine type sits at which position, the JSBSim tank each
engine burns from, the propulsion's model choice (a fixed model, or by frame budget), and what an
initial condition needs that JSBSim's initialize files cannot carry (weight, gear)."""

from __future__ import annotations

from dataclasses import dataclass, field

from .config import ConfigError, Section, open_section
from .paths import aircraft_dir

MODEL_CHOICES = ("aerothermo", "tf", "auto")


@dataclass(frozen=True)
class InitialLoading:
    """[initial_condition.NAME]: set by fly when a runscript's <use initialize="NAME"/> names it
    (JSBSim's initialize files give position, attitude and speed only), after JSBSim has run the
    initial condition and before the script's events at t = 0, the trim and the first frame.
    None: as the aircraft file leaves it."""
    gear_down: bool | None = None                      # gear_down: 0 up, 1 down
    tank_contents_lbs: tuple[float, ...] | None = None  # one per JSBSim tank, in its order
    pointmass_weight_lbs: tuple[float, ...] | None = None   # the aircraft's point masses, in order


@dataclass(frozen=True)
class Installation:
    aircraft: str
    engine_types: tuple[str, ...]
    feed_tanks: tuple[int, ...]
    model: str = "aerothermo"         # [propulsion] model: aerothermo, tf or auto
    budget_ms: float | None = None    # [propulsion] budget_ms: engine work per frame (auto)
    # [ground]: JSBSim's reference point's height above the runway on the gear, and the radio
    # altitude below which the aircraft counts as on the ground (None: weight on wheels only)
    reference_height_on_gear_ft: float | None = None
    radio_altitude_ground_ft: float = 10.0
    # [approach_idle]: the EECs' approach idle is selected in the air with the trailing-edge flaps
    # at or beyond flaps_deg or (gear_down) the gear down, and held hold_s after touchdown (None:
    # the aircraft gives no approach idle)
    approach_flaps_deg: float | None = None
    approach_gear_down: bool = False
    approach_hold_s: float = 0.0
    # [initial_condition.NAME]: by initial-condition name
    initial_loading: dict[str, InitialLoading] = field(default_factory=dict)


def load_installation(aircraft: str) -> Installation:
    root = aircraft_dir()
    path = root / aircraft / "installation.toml"
    if not path.is_file():
        have = sorted(d.name for d in root.iterdir() if (d / "installation.toml").is_file()) \
            if root.is_dir() else []
        raise ConfigError(f"aircraft '{aircraft}' is not one of the plug-in's aircraft "
                          f"({', '.join(have) or 'none'}): no {path}")
    top = open_section(path)
    engines = top.data.get("engine")
    if not isinstance(engines, list) or not engines:
        raise top.fail("engine", "expected one [[engine]] table per engine position")
    types, tanks = [], []
    for k, e in enumerate(engines):
        sec = Section(path, e, f"engine[{k}].")
        types.append(sec.take_str("type"))
        tanks.append(int(sec.take_float("feed_tank", 0, 100)))
        sec.finish()
    top._used.add("engine")
    model, budget = "aerothermo", None
    if top.has("propulsion"):
        ps = top.section("propulsion")
        model = ps.take_str("model", MODEL_CHOICES)
        budget = ps.take_float("budget_ms", 0.001, 1000.0) if ps.has("budget_ms") else None
        ps.finish()
    ref_h, radalt = None, 10.0
    if top.has("ground"):
        gs = top.section("ground")
        ref_h = gs.take_float("reference_height_on_gear_ft", 0.0, 100.0)
        radalt = gs.take_float("radio_altitude_ground_ft", 0.0, 100.0)
        gs.finish()
    flaps, gear, hold = None, False, 0.0
    if top.has("approach_idle"):
        ap = top.section("approach_idle")
        flaps = ap.take_float("flaps_deg", 0.0, 90.0)
        gear = ap.take_float("gear_down", 0.0, 1.0) >= 0.5
        hold = ap.take_float("hold_after_touchdown_s", 0.0, 60.0)
        ap.finish()
    loading = {}
    if top.has("initial_condition"):
        ics = top.section("initial_condition")
        for name in list(ics.data):
            sec = ics.section(name)
            loading[name] = InitialLoading(
                sec.take_float("gear_down", 0.0, 1.0) >= 0.5 if sec.has("gear_down") else None,
                sec.take_floats("tank_contents_lbs", lo=0.0)
                if sec.has("tank_contents_lbs") else None,
                sec.take_floats("pointmass_weight_lbs", lo=0.0)
                if sec.has("pointmass_weight_lbs") else None)
            sec.finish()
        ics.finish()
    top.finish()
    return Installation(aircraft, tuple(types), tuple(tanks), model, budget, ref_h, radalt,
                        flaps, gear, hold, loading)
