"""The report's tests, in the order the report shows them (each module's TESTS)."""

from __future__ import annotations

import importlib

from . import QtgTest

MODULES = ("transients", "cruise", "start", "flight", "envelope", "consistency", "grid")


def tests() -> list[QtgTest]:
    out: list[QtgTest] = []
    for name in MODULES:
        out.extend(importlib.import_module(f"{__package__}.{name}").TESTS)
    return out
