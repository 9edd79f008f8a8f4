"""Command line: python -m plugin {engine, ratings, bench, fly, tf-generate, qtg, instructor,
view} ..."""

from __future__ import annotations

import argparse
import sys

from .cli import bench, engine, fly, instructor, qtg, ratings, tf_generate, view


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m plugin",
                                 description="Real-time propulsion plug-in for JSBSim")
    sub = ap.add_subparsers(dest="command", required=True)
    for cmd in (engine, ratings, bench, fly, tf_generate, qtg, instructor, view):
        cmd.add_parser(sub)
    return ap


# the commands that run no engine (nothing to compile)
NO_KERNELS = ("view", "instructor")


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.command not in NO_KERNELS:
        from .cycle import subidle_kernel, turbofan_kernel, turbojet_kernel   # every kernel
        from .jit import announce
        from .tf import model
        assert subidle_kernel and turbofan_kernel and turbojet_kernel and model
        if announce(lambda m: print(m, file=sys.stderr, flush=True)):
            from .cli.warm import compile_all       # all at once: later commands only load
            print(f"  compiled in {compile_all():.0f} s", file=sys.stderr, flush=True)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
