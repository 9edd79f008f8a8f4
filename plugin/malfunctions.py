"""Malfunctions: the catalogue (data) and the bus.

The catalogue's entries are shared by every engine type (engines/malfunctions.toml: id, system,
kind, what it acts on, the indications to expect, who lists it); what severity 1 means on an engine
is that engine's engines/<type>/malfunctions.toml (an entry it does not name is not available on
it). Every source (runscript property, command line, MAVLink, tests) submits the same commands to
the bus: insert (engine, id, severity or sensor mode, onset delay, ramp time) and clear (one, or
all of an engine). Per engine and frame the bus turns the active malfunctions into effects: the
components' Health, the model's Faults, the systems' SystemFaults and an EGT added at the
exhaust's probes (pooled fuel burning in the tailpipe). The models and systems read those records
and never learn where a malfunction came from.

Randomness (fuel-flow fluctuation, garbage and intermittent sensors) comes from plugin/noise.py:
a pure hash of (seed, engine, entry, time step), so the same flight gives the same trace.

Some entries are processes rather than fixed offsets, each written out below: a compressor stall
(on the stall characteristic, cycling at the surge period, recovering or locked in), the surge
margin that vsv-off-schedule and bleed-valve-stuck consume on transients (a stall when it runs
out), a bearing's distress over minutes of running (and oil starvation inserting one), a tailpipe
fire's pooled fuel, and a seizure's rub (vibration while the rotor still turns).
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

from . import noise
from .config import ConfigError, load_toml
from .interfaces import (NEW, NO_EFFECTS, NO_FAULTS, NO_SYSTEM_FAULTS, EngineEffects, Faults,
                         Health, SensorFaults, SystemFaults)
from .paths import engines_dir

KINDS = ("severity", "sensor", "loops")
SENSOR_MODES = {1: "off", 2: "stuck", 3: "garbage", 4: "wrong", 5: "slow", 6: "delayed",
                7: "intermittent"}
# sensor entry -> SensorFaults field
SENSOR_OF = {"sensor-n1": "n1", "sensor-n2": "n2", "sensor-egt": "egt",
             "sensor-fuel-flow": "fuel_flow", "sensor-oil-pressure": "oil_pressure",
             "sensor-oil-temperature": "oil_temperature", "sensor-oil-quantity": "oil_quantity",
             "sensor-vibration": "vibration"}
THROTTLE_IDLE_NORM = 0.02       # the lever counts as at idle below this (a locked stall clears)
HEALTH_KEYS = Health._fields
IMBALANCE_KEYS = ("imbalance_n1", "imbalance_n2")
# what each entry's magnitudes may name (engines/<type>/malfunctions.toml); health and imbalance
# keys scale with severity
_GAS = HEALTH_KEYS + IMBALANCE_KEYS
ALLOWED_KEYS = {
    "fan-damage": _GAS, "hpc-deterioration": _GAS, "hpt-deterioration": _GAS,
    "lpt-deterioration": _GAS, "severe-damage": _GAS,
    "compressor-stall": _GAS + ("depth_min", "cycle_s", "cycle_frac", "recover_s_per_severity",
                                "lock_severity", "clear_at_idle_s", "onset_s"),
    "n1-seizure": ("lp_drag_lbf_ft", "develop_s") + IMBALANCE_KEYS,
    "n2-seizure": ("hp_drag_lbf_ft", "develop_s") + IMBALANCE_KEYS,
    "rollback": ("min_pph", "drift_s", "max_pph"),
    "fuel-flow-fluctuation": ("amplitude", "period_s"),
    "fuel-pump-failure": ("max_pph", "full_pph"),
    "fuel-leak": ("leak_pph",),
    "hot-start": ("start_fuel_scale",), "hung-start": ("start_fuel_scale",),
    "tailpipe-fire": ("delay_s", "burn_tau_s", "egt_per_lbm_s", "egt_max_degR"),
    "oil-leak": ("leak_qt_per_min",), "oil-pump-failure": ("pump_health",),
    "oil-filter-clog": ("filter_clog",),
    "bearing-failure": ("vibration_s", "vibration_full_s", "imbalance_n2", "heat_s",
                        "heat_btu_s", "seize_s", "ramp_s", "hp_drag_lbf_ft", "starvation_psid",
                        "starvation_s"),
    "vsv-off-schedule": HEALTH_KEYS + ("surge_margin_pct",),
    "bleed-valve-stuck": ("decel_use_pct_per_pct_s",),
    "surge-margin": ("design_pct", "accel_use_pct_per_pct_s", "retrigger_s",
                     "induced_severity"),
}
# the entries whose effects reach the engine model (Health or Faults): a TF engine carrying one
# runs on its aerothermo model meanwhile (sensor-n1: a lost N1 signal reverts the EEC)
MODEL_ENTRIES = ("fan-damage", "hpc-deterioration", "hpt-deterioration", "lpt-deterioration",
                 "compressor-stall", "severe-damage", "n1-seizure", "n2-seizure", "flameout",
                 "rollback", "fuel-flow-fluctuation", "fuel-pump-failure", "hot-start",
                 "hung-start", "no-light-off", "tailpipe-fire", "bearing-failure",
                 "eec-alternate-mode", "vsv-off-schedule", "bleed-valve-stuck", "sensor-n1")
NOT_ENTRIES = ("surge-margin",)
# the entries whose effect, once past onset and ramp, does not change from frame to frame: an
# engine whose active entries are all such keeps its effects record (no work per frame) until a
# command changes them; the rest are processes (stall, fluctuation, drift, rub, distress, pooled
# fuel, the surge margin's and the oil starvation's watches)
STATIC_ENTRIES = frozenset((
    "fan-damage", "hpc-deterioration", "hpt-deterioration", "lpt-deterioration",
    "severe-damage", "flameout", "fuel-pump-failure", "fuel-leak", "hot-start", "hung-start",
    "no-light-off", "starter-failure", "start-valve-stuck-open", "oil-filter-clog",
    "reverser-fails-to-deploy", "reverser-fails-to-stow", "reverser-uncommanded-deploy",
    "engine-fire", "fire-loop-fault", "eec-alternate-mode") + tuple(SENSOR_OF))     # sections of the magnitudes file that are models, not entries
STARVATION_RATE = 3.0   # notional: a bearing starved of oil distresses this much faster


# ------------------------------------------------------------------------------------ catalogue
@dataclass(frozen=True)
class Entry:
    index: int                  # position in the catalogue (the MAVLink index)
    id: str
    system: str
    kind: str
    acts_on: str
    indications: str
    listed_by: tuple


@dataclass(frozen=True)
class Catalogue:
    entries: tuple              # Entry, by index
    by_id: dict = field(repr=False)

    def entry(self, mid: str) -> Entry:
        e = self.by_id.get(mid)
        if e is None:
            raise ValueError(f"malfunction {mid!r} is not in the catalogue (one of "
                             + ", ".join(x.id for x in self.entries) + ")")
        return e


def catalogue_path() -> Path:
    return engines_dir() / "malfunctions.toml"


def load_catalogue(path: Path | None = None) -> Catalogue:
    """engines/malfunctions.toml, strictly: every entry has exactly its six keys."""
    path = path or catalogue_path()
    data = load_toml(path)
    entries = []
    for k, (mid, t) in enumerate(data.items()):
        if not isinstance(t, dict):
            raise ConfigError(f"{path}: key '{mid}': expected a table (one per entry)")
        need = ("system", "kind", "acts_on", "indications", "listed_by")
        missing = [n for n in need if n not in t]
        extra = sorted(set(t) - set(need))
        if missing or extra:
            raise ConfigError(f"{path}: key '{mid}.{(missing or extra)[0]}': "
                              + ("missing" if missing else "unknown key (allowed: "
                                 + ", ".join(need) + ")"))
        if t["kind"] not in KINDS:
            raise ConfigError(f"{path}: key '{mid}.kind': '{t['kind']}' is not one of "
                              + ", ".join(KINDS))
        if not isinstance(t["listed_by"], list) or not t["listed_by"]:
            raise ConfigError(f"{path}: key '{mid}.listed_by': a non-empty list of references")
        if t["kind"] == "sensor" and mid not in SENSOR_OF:
            raise ConfigError(f"{path}: key '{mid}.kind': no sensor chain is named {mid!r}")
        entries.append(Entry(k, mid, str(t["system"]), t["kind"], str(t["acts_on"]),
                             str(t["indications"]), tuple(str(x) for x in t["listed_by"])))
    return Catalogue(tuple(entries), {e.id: e for e in entries})


def load_magnitudes(engine_dir: Path, cat: Catalogue) -> dict | None:
    """engines/<type>/malfunctions.toml: {id: {key: float}} for the entries available on that
    engine; None when the engine has no such file (no malfunctions available)."""
    path = engine_dir / "malfunctions.toml"
    if not path.is_file():
        return None
    data = load_toml(path)
    out = {}
    for mid, t in data.items():
        if mid not in NOT_ENTRIES:
            cat_entry = cat.by_id.get(mid)
            if cat_entry is None:
                raise ConfigError(f"{path}: key '{mid}': not in the catalogue {catalogue_path()}")
        if not isinstance(t, dict):
            raise ConfigError(f"{path}: key '{mid}': expected a table")
        allowed = ALLOWED_KEYS.get(mid, ())
        vals = {}
        for key, v in t.items():
            if key not in allowed:
                raise ConfigError(f"{path}: key '{mid}.{key}': unknown key (allowed: "
                                  + (", ".join(allowed) or "none") + ")")
            if isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v):
                raise ConfigError(f"{path}: key '{mid}.{key}': expected a number, got {v!r}")
            vals[key] = float(v)
        out[mid] = vals
    for mid in ("compressor-stall", "bearing-failure", "rollback", "tailpipe-fire",
                "fuel-flow-fluctuation", "fuel-pump-failure", "n1-seizure", "n2-seizure"):
        if mid in out:
            miss = [k for k in ALLOWED_KEYS[mid] if k not in out[mid] and k not in _GAS]
            if miss:
                raise ConfigError(f"{path}: key '{mid}.{miss[0]}': missing")
    if ("vsv-off-schedule" in out or "bleed-valve-stuck" in out) and "surge-margin" not in out:
        raise ConfigError(f"{path}: key 'surge-margin': missing (vsv-off-schedule and "
                          "bleed-valve-stuck need the surge-margin model)")
    return out


# ------------------------------------------------------------------------------------ commands
class Command(NamedTuple):
    """One command to the bus, from any source. engine: 0..n-1, or -1 for every engine. action:
    insert, clear (one entry) or clear-all (every entry of the engine). value: severity 0..1,
    a sensor mode 1..7 or a loop count 1..2 (0 with insert: clear). source: for the event text."""
    action: str
    engine: int
    id: str = ""
    value: float = 1.0
    onset_s: float = 0.0
    ramp_s: float = 0.0
    source: str = "command"


def insert(engine: int, mid: str, value: float = 1.0, onset_s: float = 0.0,
           ramp_s: float = 0.0, source: str = "command") -> Command:
    return Command("insert", engine, mid, value, onset_s, ramp_s, source)


def clear(engine: int, mid: str, source: str = "command") -> Command:
    return Command("clear", engine, mid, 0.0, 0.0, 0.0, source)


def clear_all(engine: int, source: str = "command") -> Command:
    return Command("clear-all", engine, "", 0.0, 0.0, 0.0, source)


def value_text(entry: Entry, value: float) -> str:
    if entry.kind == "sensor":
        return f"mode {int(value)} ({SENSOR_MODES[int(value)]})"
    if entry.kind == "loops":
        return "one loop" if int(value) == 1 else "both loops"
    return f"severity {value:g}"


# ------------------------------------------------------------------------------------ effects
class FrameContext(NamedTuple):
    """What the bus reads of an engine each frame (its last outputs and the crew's lever)."""
    n1_pct: float
    n2_pct: float
    lit: bool
    phase: str
    fuel_flow_pph: float
    throttle_norm: float
    oil_pressure_psid: float


NEUTRAL = NO_EFFECTS



@dataclass
class Active:
    """One inserted malfunction on one engine (the bus's own bookkeeping)."""
    entry: Entry
    value: float
    t_insert_s: float
    onset_s: float
    ramp_s: float
    source: str
    mem: dict = field(default_factory=dict)     # the entry's process state (stall, bearing...)
    started: bool = False                       # past its onset (said once)


class _Acc:
    """Accumulates the effects of an engine's active entries for one frame."""

    def __init__(self) -> None:
        self.health = {}
        self.faults = {}
        self.sys = {}
        self.sensors = {}
        self.egt_add = 0.0

    def add_health(self, key: str, d: float) -> None:
        self.health[key] = self.health.get(key, 0.0) + d

    def add_sys(self, key: str, d: float) -> None:
        self.sys[key] = self.sys.get(key, 0.0) + d

    def max_sys(self, key: str, v) -> None:
        self.sys[key] = max(self.sys.get(key, v), v)

    def effects(self) -> EngineEffects:
        h = NEW
        if self.health:
            h = Health(**{k: max(0.05, 1.0 + d) for k, d in self.health.items()})
        f = Faults(**self.faults) if self.faults else NO_FAULTS
        sy = dict(self.sys)
        if self.sensors:
            sy["sensors"] = SensorFaults(**self.sensors)
        s = SystemFaults(**sy) if sy else NO_SYSTEM_FAULTS
        if h is NEW and f is NO_FAULTS and s is NO_SYSTEM_FAULTS and self.egt_add == 0.0:
            return NEUTRAL
        return EngineEffects(h, f, s, self.egt_add)


def _ramp(x: float) -> float:
    return 0.0 if x <= 0.0 else (1.0 if x >= 1.0 else x)


# ------------------------------------------------------------------------------------ the bus
class Bus:
    """The malfunctions of every engine of an aircraft: commands in, effects per frame out.

    types: the engine type name of each position; magnitudes: {type: load_magnitudes(...)};
    seed: the noise's seed (the same seed and commands give the same flight)."""

    def __init__(self, types: list[str], catalogue: Catalogue, magnitudes: dict,
                 seed: int = 0) -> None:
        self.cat = catalogue
        self.types = list(types)
        self.n = len(types)
        self.mags = [magnitudes.get(t) or {} for t in types]
        self.seed = seed
        self.active: list[dict] = [{} for _ in types]    # per engine: id -> Active
        self.effects: list[EngineEffects] = [NEUTRAL] * self.n
        self.events: list[tuple[float, str]] = []
        self._pending: list[Command] = []
        self._n2_last = [None] * self.n
        self._n2dot = [0.0] * self.n
        self._surge_quiet_until = [-math.inf] * self.n
        self._starve_s = [0.0] * self.n
        self.changed = False       # the set of active malfunctions changed in the last update
        self.masks = [0] * self.n  # per engine: bit k set = catalogue entry k active
        self._settled = [False] * self.n   # effects that hold until a command changes them

    # ------------------------------------------------------------- commands
    def available(self, engine: int, mid: str) -> bool:
        return mid in self.mags[engine]

    def check(self, cmd: Command) -> None:
        """Refuse a command that cannot be carried out, with the reason (ValueError)."""
        if cmd.action not in ("insert", "clear", "clear-all"):
            raise ValueError(f"malfunction action {cmd.action!r}: insert, clear or clear-all")
        if not (cmd.engine == -1 or 0 <= cmd.engine < self.n):
            raise ValueError(f"engine {cmd.engine}: this aircraft has engines 0..{self.n - 1} "
                             "(or all)")
        if cmd.action == "clear-all":
            return
        e = self.cat.entry(cmd.id)
        for i in self._engines(cmd.engine):
            if not self.available(i, e.id):
                raise ValueError(f"malfunction {e.id!r} is not available on engine {i} "
                                 f"({self.types[i]}: engines/{self.types[i]}/malfunctions.toml "
                                 "does not name it)")
        if cmd.action == "clear":
            return
        v = cmd.value
        if not math.isfinite(v):
            raise ValueError(f"{e.id}: value {v!r} is not a number")
        if e.kind == "severity" and not 0.0 <= v <= 1.0:
            raise ValueError(f"{e.id}: severity {v:g} is outside 0..1")
        if e.kind == "sensor" and (v != int(v) or not 0 <= v <= 7):
            raise ValueError(f"{e.id}: sensor mode {v:g} is not one of 0 (clear), "
                             + ", ".join(f"{k} {n}" for k, n in SENSOR_MODES.items()))
        if e.kind == "loops" and v not in (0, 1, 2):
            raise ValueError(f"{e.id}: {v:g} loops: 1 (one loop faulted) or 2 (both)")
        for name, x in (("onset delay", cmd.onset_s), ("ramp time", cmd.ramp_s)):
            if not (math.isfinite(x) and 0.0 <= x <= 86400.0):
                raise ValueError(f"{e.id}: {name} {x:g} s is outside 0..86400 s")

    def submit(self, cmd: Command) -> None:
        """Queue a command (checked now: ValueError when it cannot be carried out); it acts at
        the next update, so that its effect starts in the next engine step."""
        self.check(cmd)
        self._pending.append(cmd)

    def idle(self) -> bool:
        """Nothing queued and nothing active: the frame need not ask for effects."""
        return not self._pending and not any(self.active)

    def _engines(self, engine: int):
        return range(self.n) if engine == -1 else (engine,)

    def _apply(self, t_s: float, cmd: Command) -> None:
        for i in self._engines(cmd.engine):
            act = self.active[i]
            if cmd.action == "clear-all":
                for mid in list(act):
                    self._remove(t_s, i, mid, f"cleared ({cmd.source}: all of the engine)")
                continue
            e = self.cat.entry(cmd.id)
            if cmd.action == "clear" or cmd.value == 0.0:
                if e.id in act:
                    self._remove(t_s, i, e.id, f"cleared ({cmd.source})")
                continue
            old = act.get(e.id)
            self._settled[i] = False
            a = Active(e, float(cmd.value), t_s, cmd.onset_s, cmd.ramp_s, cmd.source)
            if old is not None and old.started and e.kind == "severity":
                a.mem = old.mem            # a new severity continues the process (stall, bearing)
            act[e.id] = a
            timing = (f", onset in {cmd.onset_s:g} s" if cmd.onset_s > 0 else "") + (
                f", ramp {cmd.ramp_s:g} s" if cmd.ramp_s > 0 else "")
            self.events.append((t_s, f"engine {i}: malfunction {e.id} "
                                     f"{'changed to' if old else 'inserted:'} "
                                     f"{value_text(e, cmd.value)}{timing} ({cmd.source})"))
            self.changed = True

    def _remove(self, t_s: float, i: int, mid: str, why: str) -> None:
        self._settled[i] = False
        if self.active[i].pop(mid, None) is not None:
            self.events.append((t_s, f"engine {i}: malfunction {mid} {why}"))
            self.changed = True

    # ------------------------------------------------------------- per frame
    def update(self, t_s: float, dt_s: float, ctx: list[FrameContext]) -> list[EngineEffects]:
        """The effects of every engine for the frame at t_s (commands queued since the last
        update applied first); ctx: each engine's last outputs."""
        self.changed = False
        if self._pending:
            pend, self._pending = self._pending, []
            for cmd in pend:
                self._apply(t_s, cmd)
        for i in range(self.n):
            act = self.active[i]
            if not act:
                self.effects[i] = NEUTRAL
                self._n2_last[i] = None
                self._settled[i] = False
                continue
            if self._settled[i]:
                continue                    # nothing in them changes until a command
            self.effects[i] = self._engine(t_s, dt_s, i, ctx[i])
            self._settled[i] = all(
                a.entry.id in STATIC_ENTRIES and a.started
                and t_s >= a.t_insert_s + a.onset_s + a.ramp_s for a in act.values())
        if self.changed:
            self.masks = [sum(1 << a.entry.index for a in act.values()) for act in self.active]
        return self.effects

    def active_ids(self, i: int) -> tuple:
        return tuple(sorted(self.active[i]))

    def active_text(self, i: int) -> str:
        """Engine i's active malfunctions as the CSV, the summary and the recording say them:
        id=value joined by '+' ("" when none)."""
        act = self.active[i]
        return "+".join(f"{m}={act[m].value:g}" for m in sorted(act)) if act else ""

    def _engine(self, t_s: float, dt_s: float, i: int, c: FrameContext) -> EngineEffects:
        mags = self.mags[i]
        acc = _Acc()
        # N2 rate (the surge-margin model), filtered over about 0.2 s
        last = self._n2_last[i]
        if last is not None and dt_s > 0.0:
            a = 1.0 - math.exp(-dt_s / 0.2)
            self._n2dot[i] += ((c.n2_pct - last) / dt_s - self._n2dot[i]) * a
        self._n2_last[i] = c.n2_pct
        for mid, a in list(self.active[i].items()):
            t_on = a.t_insert_s + a.onset_s
            if t_s < t_on - 1e-9:
                continue
            if not a.started:
                a.started = True
                if a.onset_s > 0.0:
                    self.events.append((t_s, f"engine {i}: malfunction {mid} active "
                                             f"({value_text(a.entry, a.value)})"))
            s = a.value * (_ramp((t_s - t_on) / a.ramp_s) if a.ramp_s > 0.0 else 1.0)
            m = mags.get(mid, {})
            fn = _EFFECTS.get(mid)
            if a.entry.kind == "sensor":
                acc.sensors[SENSOR_OF[mid]] = int(a.value)
            elif fn is not None:
                fn(self, i, a, s, m, t_s, dt_s, c, acc)
            else:
                _scaled(self, i, a, s, m, t_s, dt_s, c, acc)
        self._surge(t_s, i, c, acc)
        self._starvation(t_s, dt_s, i, c)
        return acc.effects()

    # ------------------------------------------------------------- processes
    def _surge(self, t_s: float, i: int, c: FrameContext, acc: _Acc) -> None:
        """The HPC's surge margin on transients (only while an entry takes some of it away): a
        stall when it runs out (a recoverable one), no new one for a while after."""
        act = self.active[i]
        vsv, blv = act.get("vsv-off-schedule"), act.get("bleed-valve-stuck")
        if (vsv is None or not vsv.started) and (blv is None or not blv.started):
            return
        sm = self.mags[i]["surge-margin"]
        rate = self._n2dot[i]
        margin = sm["design_pct"] - sm["accel_use_pct_per_pct_s"] * max(rate, 0.0)
        why = []
        if vsv is not None and vsv.started:
            margin -= self.mags[i]["vsv-off-schedule"].get("surge_margin_pct", 0.0) * vsv.value
            why.append("vsv-off-schedule")
        if blv is not None and blv.started:
            margin -= (self.mags[i]["bleed-valve-stuck"]["decel_use_pct_per_pct_s"]
                       * blv.value * max(-rate, 0.0))
            why.append("bleed-valve-stuck")
        if margin < 0.0 and "compressor-stall" not in act and c.lit \
                and t_s >= self._surge_quiet_until[i] and "compressor-stall" in self.mags[i]:
            sev = sm["induced_severity"]
            act["compressor-stall"] = Active(self.cat.entry("compressor-stall"), sev, t_s, 0.0,
                                             0.0, "surge margin", {}, True)
            self._surge_quiet_until[i] = t_s + sm["retrigger_s"]
            self.changed = True
            self.events.append((t_s, f"engine {i}: surge margin used up ({', '.join(why)}, "
                                     f"N2 rate {rate:+.1f} %/s): compressor stall"))

    def _starvation(self, t_s: float, dt_s: float, i: int, c: FrameContext) -> None:
        """A running engine starved of oil pressure long enough: bearing distress begins."""
        act = self.active[i]
        bf = self.mags[i].get("bearing-failure")
        if bf is None or "bearing-failure" in act:
            self._starve_s[i] = 0.0
            return
        if c.lit and c.oil_pressure_psid < bf["starvation_psid"]:
            self._starve_s[i] += dt_s
            if self._starve_s[i] >= bf["starvation_s"]:
                act["bearing-failure"] = Active(self.cat.entry("bearing-failure"), 1.0, t_s, 0.0,
                                                0.0, "oil starvation", {"starved": True}, True)
                self.changed = True
                self.events.append((t_s, f"engine {i}: oil pressure below "
                                         f"{bf['starvation_psid']:g} psi for "
                                         f"{bf['starvation_s']:g} s: bearing distress begins"))
        else:
            self._starve_s[i] = 0.0

    def noise_seed(self, i: int, mid: str) -> int:
        return (self.seed * 1_000_003 + i * 7919 + zlib.crc32(mid.encode())) & 0xFFFFFFFF


# ------------------------------------------------------------------------------------ entries
def _scaled(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    """Health and imbalance changes in proportion to severity (deteriorations, damage)."""
    for k, d in m.items():
        if k in HEALTH_KEYS:
            acc.add_health(k, s * d)
        elif k in IMBALANCE_KEYS:
            acc.add_sys(k, s * d)


def _stall(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    """On the stall characteristic: the compressors' flow and efficiency collapse (over onset_s),
    cycling at the surge period; below lock_severity it recovers after a time that grows with
    severity, from lock_severity on only with the lever at idle."""
    mem = a.mem
    t0 = mem.setdefault("t0", t_s)
    age = t_s - t0
    sev = a.value
    if sev < m["lock_severity"]:
        if age >= 1.0 + m["recover_s_per_severity"] * sev:
            bus._remove(t_s, i, a.entry.id, "recovered by itself (the stall cleared)")
            return
    else:
        idle = mem.get("idle_s", 0.0)
        idle = idle + dt_s if c.throttle_norm <= THROTTLE_IDLE_NORM else 0.0
        mem["idle_s"] = idle
        if idle >= m["clear_at_idle_s"]:
            bus._remove(t_s, i, a.entry.id, "recovered with the thrust lever at idle")
            return
    depth = m["depth_min"] + sev * (1.0 - m["depth_min"])
    cyc = 1.0 - m["cycle_frac"] * (0.5 - 0.5 * math.cos(2.0 * math.pi * age / m["cycle_s"]))
    k = depth * cyc * _ramp(age / m["onset_s"]) * (s / sev if sev > 0.0 else 0.0)
    for key in HEALTH_KEYS:
        if key in m:
            acc.add_health(key, k * m[key])
    for key in IMBALANCE_KEYS:
        if key in m:
            acc.add_sys(key, depth * m[key])


def _seizure(drag_key):
    def fn(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
        """Friction torque beyond the turbine's, growing over develop_s as the rub develops;
        the rub's imbalance while the rotor turns."""
        grow = _ramp((t_s - a.t_insert_s - a.onset_s) / m["develop_s"])
        acc.faults[drag_key] = acc.faults.get(drag_key, 0.0) + s * grow * m[drag_key]
        for key in IMBALANCE_KEYS:
            if key in m:
                acc.add_sys(key, s * m[key])
    return fn


def _flameout(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    if s > 0.0:
        acc.faults["blowout"] = True


def _rollback(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    """The metering valve's reach drifts from the maximum toward min_pph over drift_s (its own
    ramp, times the insertion's ramp); severity 1 reaches min_pph."""
    t_on = a.t_insert_s + a.onset_s
    drift = _ramp((t_s - t_on) / m["drift_s"]) * s
    cap = m["max_pph"] - drift * (m["max_pph"] - m["min_pph"])
    acc.faults["fuel_max_pph"] = min(acc.faults.get("fuel_max_pph", math.inf), cap)


def _fluctuation(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    x = noise.smooth(bus.noise_seed(i, a.entry.id), t_s, m["period_s"])
    acc.faults["fuel_scale"] = acc.faults.get("fuel_scale", 1.0) * (1.0 + s * m["amplitude"] * x)


def _pump(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    cap = m["max_pph"] + (1.0 - s) * (m["full_pph"] - m["max_pph"])
    acc.faults["fuel_max_pph"] = min(acc.faults.get("fuel_max_pph", math.inf), cap)


def _start_fuel(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.faults["start_fuel_scale"] = acc.faults.get("start_fuel_scale", 1.0) * (
        1.0 + s * (m["start_fuel_scale"] - 1.0))


def _flag(key, where="faults"):
    def fn(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
        if s > 0.0:
            (acc.faults if where == "faults" else acc.sys)[key] = True
    return fn


def _fuel_leak(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.add_sys("fuel_leak_pph", s * m["leak_pph"])


def _tailpipe(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    """Light-off held off for delay_s after fuel first flows unlit; the unburned fuel pools and
    burns behind the turbine once the engine lights (EGT at the probes), no fire warning."""
    mem = a.mem
    pooled = mem.get("pooled_lbm", 0.0)
    if not c.lit and c.fuel_flow_pph > 0.0 and not mem.get("burning"):
        t_fuel = mem.setdefault("t_fuel", t_s)
        if t_s - t_fuel < m["delay_s"] * s:
            acc.faults["igniters_failed"] = True
        pooled += c.fuel_flow_pph / 3600.0 * dt_s
    elif c.lit and pooled > 0.0:
        if not mem.get("burning"):
            mem["burning"] = True
            bus.events.append((t_s, f"engine {i}: tailpipe fire: {pooled:.2f} lbm of pooled "
                                    "fuel lights behind the turbine"))
        rate = pooled / m["burn_tau_s"]
        pooled = max(0.0, pooled - rate * dt_s)
        acc.egt_add = min(m["egt_max_degR"], m["egt_per_lbm_s"] * rate)
    mem["pooled_lbm"] = pooled


def _oil_leak(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.add_sys("oil_leak_qt_per_min", s * m["leak_qt_per_min"])


def _oil_pump(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.sys["oil_pump_health"] = min(acc.sys.get("oil_pump_health", 1.0),
                                     max(0.0, 1.0 + s * m["pump_health"]))


def _filter(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.max_sys("oil_filter_clog", s * m["filter_clog"])


def _bearing(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    """Distress over minutes of running (lit): chip at once, then imbalance, then heat into the
    oil, then friction torque to seizure. Severity sets the pace; starved of oil it goes
    STARVATION_RATE times faster; shut down, it stops where it is."""
    mem = a.mem
    run = mem.get("run_s", 0.0)
    if c.lit and a.value > 0.0:
        starved = c.oil_pressure_psid < m["starvation_psid"]
        run += dt_s * a.value * (STARVATION_RATE if starved else 1.0)
    mem["run_s"] = run
    stage = (3 if run >= m["seize_s"] else 2 if run >= m["heat_s"] else
             1 if run >= m["vibration_s"] else 0)
    if stage > mem.get("stage", -1):
        mem["stage"] = stage
        bus.events.append((t_s, f"engine {i}: bearing-failure: " + (
            "debris on the chip detector", "vibration rising", "oil temperature rising",
            "friction torque rising: the spool is seizing")[stage]))
    acc.sys["chip"] = True
    acc.add_sys("imbalance_n2", m["imbalance_n2"] * _ramp(
        (run - m["vibration_s"]) / max(m["vibration_full_s"] - m["vibration_s"], 1e-9)))
    acc.add_sys("bearing_heat_btu_s", m["heat_btu_s"] * _ramp(
        (run - m["heat_s"]) / max(m["seize_s"] - m["heat_s"], 1e-9)))
    drag = m["hp_drag_lbf_ft"] * _ramp((run - m["seize_s"]) / max(m["ramp_s"], 1e-9))
    if drag > 0.0:
        acc.faults["hp_drag_lbf_ft"] = acc.faults.get("hp_drag_lbf_ft", 0.0) + drag


def _fire(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.max_sys("fire_intensity", s)


def _loops(bus, i, a, s, m, t_s, dt_s, c, acc) -> None:
    acc.max_sys("fire_loops_failed", int(a.value))


_EFFECTS = {
    "compressor-stall": _stall,
    "n1-seizure": _seizure("lp_drag_lbf_ft"),
    "n2-seizure": _seizure("hp_drag_lbf_ft"),
    "flameout": _flameout,
    "rollback": _rollback,
    "fuel-flow-fluctuation": _fluctuation,
    "fuel-pump-failure": _pump,
    "fuel-leak": _fuel_leak,
    "hot-start": _start_fuel,
    "hung-start": _start_fuel,
    "no-light-off": _flag("igniters_failed"),
    "starter-failure": _flag("starter_failed", "sys"),
    "start-valve-stuck-open": _flag("start_valve_stuck_open", "sys"),
    "tailpipe-fire": _tailpipe,
    "oil-leak": _oil_leak,
    "oil-pump-failure": _oil_pump,
    "oil-filter-clog": _filter,
    "bearing-failure": _bearing,
    "reverser-fails-to-deploy": _flag("reverser_fails_deploy", "sys"),
    "reverser-fails-to-stow": _flag("reverser_fails_stow", "sys"),
    "reverser-uncommanded-deploy": _flag("reverser_unlock", "sys"),
    "engine-fire": _fire,
    "fire-loop-fault": _loops,
    "eec-alternate-mode": _flag("n1_control_lost"),
    # vsv-off-schedule: its efficiency cost scales (_scaled); its margin is the surge model's
    # bleed-valve-stuck: only the surge model
    "bleed-valve-stuck": lambda *args: None,
}


def load_bus(types: list[str], folders: dict, seed: int = 0) -> Bus:
    """The bus for engines of these types; folders: {type: its systems folder}."""
    cat = load_catalogue()
    mags = {t: load_magnitudes(folders[t], cat) for t in set(types)}
    return Bus(types, cat, mags, seed)
