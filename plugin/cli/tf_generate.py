"""`python -m plugin tf-generate ENGINE`: transfer-function data from the engine's aerothermo
model (the method: plugin/tf/generate.py)."""

from __future__ import annotations

import datetime
import sys
import time
from pathlib import Path

from ..config import ConfigError
from ..tf import generate as gen
from ..tf import subidle_tables as st
from .common import UsageError, guarded


def add_parser(sub) -> None:
    ap = sub.add_parser("tf-generate", help="generate an engine's transfer-function model data "
                        "from its aerothermo model", description=gen.__doc__)
    ap.add_argument("engine", metavar="ENGINE", help="an engine folder name under engines/")
    ap.add_argument("--out", help="write here instead of ENGINE/tf.toml (the sub-idle tables go "
                    "beside it, as OUT_subidle.toml)")
    ap.add_argument("--subidle-only", action="store_true",
                    help="regenerate only the sub-idle tables (seconds; they come from the "
                    "low-speed gas path alone); the main tables must already be current")
    ap.add_argument("--alts", help="grid altitudes, ft, comma-separated (default "
                    + ",".join(f"{a:g}" for a in gen.ALT_FT) + ")")
    ap.add_argument("--machs", help="grid Mach numbers, comma-separated (default "
                    + ",".join(f"{m:g}" for m in gen.MACH) + ")")
    ap.set_defaults(func=guarded(main))


def _grid(text, default, name, lo, hi):
    if text is None:
        return default
    try:
        vals = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise UsageError(f"{name} {text}: not a comma-separated list of numbers") from None
    if len(vals) < 2 or any(b <= a for a, b in zip(vals, vals[1:])) \
            or not all(lo <= v <= hi for v in vals):
        raise UsageError(f"{name} {text}: give at least two increasing values in [{lo:g}, {hi:g}]")
    return vals


def _progress(show: bool, what: str, every: int):
    def progress(k, n):
        if show:
            print(f"\r  [{'#' * (30 * k // n):<30}] {k}/{n} {what}", end="", file=sys.stderr)
        elif k % every == 0 or k == n:
            print(f"  {k}/{n} {what}", file=sys.stderr)
    return progress


def main(args) -> int:
    from ..engines import load_engine, resolve_engine_dir
    folder = resolve_engine_dir(args.engine)
    eng = load_engine(folder)
    at = eng.running_model
    if at.kind != "turbofan":
        raise ConfigError(f"tf-generate {args.engine}: transfer-function models are generated for "
                          f"turbofan engines; {at.p.name} is a {at.kind}")
    out = Path(args.out) if args.out else folder / "tf.toml"
    if out.is_dir() or not out.parent.is_dir():
        raise UsageError(f"--out {out}: " + ("is a folder; give a file name" if out.is_dir()
                                             else f"the folder {out.parent} does not exist"))
    alts = _grid(args.alts, gen.ALT_FT, "--alts", 0.0, 50000.0)
    machs = _grid(args.machs, gen.MACH, "--machs", 0.0, 0.95)
    t0 = time.perf_counter()
    show = sys.stderr.isatty()
    prov = dict(generator="plugin.tf.generate", generator_version=gen.GENERATOR_VERSION,
                engine=at.p.name, engine_data_sha256=gen.data_hash(folder),
                date=datetime.date.today().isoformat())
    if args.subidle_only:
        from ..tf.model import load_tf
        load_tf(folder, at)                # refuses main tables made from other engine data
    else:
        nodes = gen.baselines(at, _progress(show, "flight conditions", 5), alts, machs)
        if show:
            print(file=sys.stderr)
        gen.write_toml(out, nodes, prov, alts, machs)
        print(f"{out}: {len(nodes)} flight conditions x up to {len(gen.LEVERS)} power settings "
              f"in {time.perf_counter() - t0:.1f} s")
    t1 = time.perf_counter()
    table, filled = st.generate(eng, _progress(show, "sub-idle slices", 20))
    if show:
        print(file=sys.stderr)
    out_low = out.with_name(out.stem + "_subidle" + out.suffix)
    st.write_toml(out_low, table, filled, dict(prov, generator="plugin.tf.subidle_tables",
                                              generator_version=st.VERSION))
    print(f"{out_low}: {table[..., 0].size} sub-idle points ({len(filled)} filled by "
          f"extrapolation) in {time.perf_counter() - t1:.1f} s")
    return 0
