"""Strict TOML loading: every key is checked, unknown or missing keys are errors.

A ``Section`` wraps one TOML table; ``take_*`` reads a key with its type and allowed range and
``finish()`` refuses keys nobody read. Errors name the file, the key and what was allowed.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path


class ConfigError(ValueError):
    """Malformed engine or installation data (file, key and reason in the message)."""


def load_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None


class Section:
    """One TOML table being read; tracks which keys were used."""

    def __init__(self, path: Path, data: dict, prefix: str = "") -> None:
        self.path = path
        self.data = data
        self.prefix = prefix
        self._used: set[str] = set()

    def _name(self, key: str) -> str:
        return f"{self.prefix}{key}"

    def fail(self, key: str, why: str) -> ConfigError:
        return ConfigError(f"{self.path}: key '{self._name(key)}': {why}")

    def has(self, key: str) -> bool:
        return key in self.data

    def _raw(self, key: str):
        if key not in self.data:
            raise self.fail(key, "missing")
        self._used.add(key)
        return self.data[key]

    def take_float(self, key: str, lo: float = -math.inf, hi: float = math.inf) -> float:
        v = self._raw(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(key, f"expected a number, got {v!r}")
        v = float(v)
        if not (lo <= v <= hi) or math.isnan(v):
            raise self.fail(key, f"{v} is outside the allowed range [{lo}, {hi}]")
        return v

    def take_str(self, key: str, allowed: tuple[str, ...] | None = None) -> str:
        v = self._raw(key)
        if not isinstance(v, str):
            raise self.fail(key, f"expected a string, got {v!r}")
        if allowed is not None and v not in allowed:
            raise self.fail(key, f"'{v}' is not one of {', '.join(allowed)}")
        return v

    def take_floats(self, key: str, n: int | None = None, min_len: int = 1,
                    increasing: bool = False, lo: float = -math.inf,
                    hi: float = math.inf) -> tuple[float, ...]:
        v = self._raw(key)
        if not isinstance(v, list) or not all(
                isinstance(e, (int, float)) and not isinstance(e, bool) for e in v):
            raise self.fail(key, f"expected a list of numbers, got {v!r}")
        out = tuple(float(e) for e in v)
        if n is not None and len(out) != n:
            raise self.fail(key, f"expected {n} values, got {len(out)}")
        if len(out) < min_len:
            raise self.fail(key, f"expected at least {min_len} values, got {len(out)}")
        if increasing and any(b <= a for a, b in zip(out, out[1:])):
            raise self.fail(key, "values must be strictly increasing")
        bad = [e for e in out if not (lo <= e <= hi) or math.isnan(e)]
        if bad:
            raise self.fail(key, f"value {bad[0]} is outside the allowed range [{lo}, {hi}]")
        return out

    def section(self, key: str) -> "Section":
        v = self._raw(key)
        if not isinstance(v, dict):
            raise self.fail(key, "expected a table")
        return Section(self.path, v, f"{self._name(key)}.")

    def finish(self) -> None:
        extra = sorted(set(self.data) - self._used)
        if extra:
            raise self.fail(extra[0], "unknown key (allowed: "
                            + ", ".join(sorted(self._used)) + ")")


def open_section(path: Path) -> Section:
    return Section(path, load_toml(path))


def open_named(folder: Path, files: Section, key: str) -> Section:
    """The data file that key of a [files] table names, relative to the engine folder."""
    name = files.take_str(key)
    path = folder / name
    if not path.is_file():
        where = (f" (paths in [files] are relative to the engine folder: {name} needs "
                 f"{path.resolve().parent} beside it)" if ".." in Path(name).parts else "")
        raise files.fail(key, f"file {path.resolve()} not found{where}")
    return open_section(path)


# ---------------------------------------------------------------- dataclass schemas
# A dataclass declares its data keys with num()/nums()/text(); load() reads exactly those keys from a
# Section (strictly: unknown keys are refused) and builds the instance. Fields without a spec must be
# passed to load() by the caller (derived or nested values).

def num(lo: float = -math.inf, hi: float = math.inf, *, key: str | None = None):
    """A float field read from the data, allowed range [lo, hi]."""
    from dataclasses import field
    return field(metadata={"spec": ("float", key, dict(lo=lo, hi=hi))})


def nums(n: int | str | None = None, *, min_len: int = 1, increasing: bool = False,
         lo: float = -math.inf, hi: float = math.inf, key: str | None = None):
    """A list of floats; n is a length or the name of a field whose length it must have."""
    from dataclasses import field
    return field(metadata={"spec": ("floats", key, dict(n=n, min_len=min_len,
                                                         increasing=increasing, lo=lo, hi=hi))})


def text(allowed: tuple[str, ...] | None = None, *, key: str | None = None):
    from dataclasses import field
    return field(metadata={"spec": ("str", key, dict(allowed=allowed))})


def load(cls, s: Section, **given):
    """An instance of dataclass cls from section s: every spec'd field from its key."""
    from dataclasses import fields
    kwargs = dict(given)
    later = []
    for f in fields(cls):
        if f.name in kwargs or "spec" not in f.metadata:
            continue
        kind, key, opts = f.metadata["spec"]
        key = key or f.name
        if kind == "float":
            kwargs[f.name] = s.take_float(key, opts["lo"], opts["hi"])
        elif kind == "str":
            kwargs[f.name] = s.take_str(key, opts["allowed"])
        elif isinstance(opts["n"], str):
            later.append((f.name, key, opts))
        else:
            kwargs[f.name] = s.take_floats(key, **opts)
    for name, key, opts in later:
        kwargs[name] = s.take_floats(key, **dict(opts, n=len(kwargs[opts["n"]])))
    s.finish()
    return cls(**kwargs)
