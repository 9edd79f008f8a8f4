"""What every command shares: usage errors (one line, exit status 2), warnings said once,
number formatting for CSV files."""

from __future__ import annotations

import sys

from ..config import ConfigError


class UsageError(Exception):
    """Bad option or input: reported in one line, exit status 2."""


def guarded(run):
    """A command's main: bad input and bad data are one line on stderr and exit status 2."""
    def main(args) -> int:
        try:
            return run(args)
        except (UsageError, ConfigError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    return main


class Warnings:
    """Warnings printed once each, on stderr."""

    def __init__(self, stream=None) -> None:
        self.seen: set[str] = set()
        self.stream = stream

    def __call__(self, msg: str) -> None:
        if msg not in self.seen:
            self.seen.add(msg)
            print(f"warning: {msg}", file=self.stream or sys.stderr)


def fmt(v) -> str:
    if isinstance(v, bool):
        return str(int(v))
    return f"{v:.9g}" if isinstance(v, float) else str(v)


def positive_int(name: str):
    """argparse type: an integer of 1 or more, else a one-line usage error naming the option."""
    return _positive(name, int, "an integer", lambda v: v >= 1, "must be 1 or more")


def positive_float(name: str):
    """argparse type: a finite number above 0."""
    import math
    return _positive(name, float, "a number", lambda v: math.isfinite(v) and v > 0.0,
                     "must be above 0")


def _positive(name: str, kind, what: str, ok, why: str):
    import argparse

    def conv(text: str):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} {text}: not {what}") from None
        if not ok(v):
            raise argparse.ArgumentTypeError(f"{name} {text}: {why}")
        return v
    return conv
