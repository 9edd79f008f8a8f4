"""Command line: python -m plugin {engine, bench, fly, tf-generate, view} ..."""

from __future__ import annotations

import argparse
import sys

from . import bench, engine_cli, fly
from .tf import generate as tf_generate


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m plugin",
                                 description="Real-time propulsion plug-in for JSBSim")
    sub = ap.add_subparsers(dest="command", required=True)
    engine_cli.add_parser(sub)
    bench.add_parser(sub)
    fly.add_parser(sub)
    tf_generate.add_parser(sub)
    v = sub.add_parser("view", help="open a recording in the Rerun viewer shipped with rerun-sdk")
    v.add_argument("file", metavar="FILE")
    v.set_defaults(func=view)
    return ap


def view(args) -> int:
    import shutil
    import subprocess
    from pathlib import Path
    path = Path(args.file)
    if not path.is_file():
        print(f"error: {args.file}: no such recording", file=sys.stderr)
        return 2
    exe = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")
    if exe is None:
        print("error: the Rerun viewer (rerun-sdk) is not installed", file=sys.stderr)
        return 2
    return subprocess.run([exe, str(path)]).returncode


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
