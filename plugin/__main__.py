"""Command line: python -m plugin {engine, bench, fly} ..."""

from __future__ import annotations

import argparse
import sys

from . import bench, engine_cli, fly


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m plugin",
                                 description="Real-time propulsion plug-in for JSBSim")
    sub = ap.add_subparsers(dest="command", required=True)
    engine_cli.add_parser(sub)
    bench.add_parser(sub)
    fly.add_parser(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
