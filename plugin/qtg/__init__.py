"""Objective tests in the manner of a Qualification Test Guide (14 CFR Part 60): every engine
figure against its reference, a plot per test (`python -m plugin qtg`).

A test module defines functions `run(ctx) -> list[Result]` and registers them in catalogue.py.
Every Result says what its reference is (`kind`):
  public      a public figure or band, its source in ../shared/reference/
  regulatory  a regulatory limit (14 CFR 33, Part 60 tolerances)
  aerothermo  the aerothermo model of the same engine (for the TF model: AIR4548B's +-2 % steady,
              +-5 % transient)
  peer        another simulation shown beside ours (the stock JSBSim B747): no pass or fail
  none        no public reference found: shown, no pass or fail
  error       the test raised before its end: a failure, whatever its reference would be
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

KINDS = ("public", "regulatory", "aerothermo", "peer", "none", "error")
MODELS = ("aerothermo", "tf")


@dataclass
class Series:
    """A measured trace (or points) of a plot."""
    name: str
    x: list[float]
    y: list[float]
    points: bool = False          # markers instead of a line (grids, envelopes)


@dataclass
class Band:
    """A reference drawn on a plot: a band lo..hi over x (scalars: across the whole plot; lists:
    per x), a line where lo == hi."""
    name: str
    lo: float | list[float]
    hi: float | list[float]
    x: list[float] | None = None


@dataclass
class Plot:
    title: str
    x_label: str                  # with its unit: "time s", "KCAS kt"
    y_label: str
    series: list[Series] = field(default_factory=list)
    bands: list[Band] = field(default_factory=list)


@dataclass
class Result:
    """One objective test's outcome. measured / reference: name -> value (reference values may be
    [lo, hi] bands); tolerance: how close is close enough, in words; passed: None where the
    reference gives no verdict (peer, none)."""
    id: str
    title: str
    condition: str
    measured: dict
    reference: dict
    tolerance: str
    source: str
    kind: str
    passed: bool | None
    plots: list[Plot] = field(default_factory=list)
    model: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"{self.id}: reference kind {self.kind!r} is not one of {KINDS}")
        if self.kind in ("peer", "none") and self.passed is not None:
            raise ValueError(f"{self.id}: a {self.kind} reference gives no pass or fail")
        if self.kind == "error" and self.passed is not False:
            raise ValueError(f"{self.id}: an error is a failure")

    def record(self) -> dict:
        """The results.json entry."""
        return {"id": self.id, "title": self.title, "condition": self.condition,
                "measured": self.measured, "reference": self.reference,
                "tolerance": self.tolerance, "source": self.source, "kind": self.kind,
                "model": self.model, "pass": self.passed}


@dataclass
class Context:
    """What a test is run with: the engine model(s) to test, quick (a reduced set for tests),
    progress(text) for long tests, and engines loaded once for the whole report."""
    models: tuple[str, ...] = MODELS
    quick: bool = False
    progress: Callable[[str], None] = lambda text: None
    _engines: dict = field(default_factory=dict)

    def engine(self, name: str, model: str = "aerothermo"):
        from ..engines import load_engine
        key = (name, model)
        if key not in self._engines:
            self._engines[key] = load_engine(name, model=model)
        return self._engines[key]


@dataclass(frozen=True)
class QtgTest:
    """A registered test: an id prefix, what it shows, its run function."""
    id: str
    title: str
    run: Callable[[Context], list[Result]]


def within(value: float, lo: float, hi: float) -> bool:
    return lo <= value <= hi


def rel_within(value: float, ref: float, tol_frac: float) -> bool:
    return abs(value - ref) <= tol_frac * abs(ref)
