"""python -m plugin view FILE: open a Rerun recording (.rrd).

With a display, the native Rerun viewer shipped with rerun-sdk. Without one (no DISPLAY or
WAYLAND_DISPLAY on Linux), use --web: the recording is served to Rerun's web viewer on 127.0.0.1
only, the command prints the address to open in a browser on this machine, and serves until Ctrl-C.
From another machine, forward both ports first: ssh -L 9090:127.0.0.1:9090 -L 9876:127.0.0.1:9876.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from urllib.parse import quote

LOOPBACK = "127.0.0.1"
WEB_PORT = 9090      # the web viewer's page (HTTP)
GRPC_PORT = 9876     # the gRPC proxy the page streams the recording from
START_TIMEOUT_S = 30.0
_ANSI = re.compile(r"\x1b\[[0-9;]*m")


def add_parser(sub) -> None:
    ap = sub.add_parser("view", help="open a recording in the Rerun viewer (native, or --web)",
                        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    _arguments(ap)
    ap.set_defaults(func=run)


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("file", metavar="FILE", help="a Rerun recording (.rrd)")
    ap.add_argument("--web", action="store_true",
                    help="serve the recording to Rerun's web viewer on 127.0.0.1 instead")
    ap.add_argument("--port", type=_port, default=WEB_PORT,
                    help=f"with --web: port of the web viewer's page (default {WEB_PORT})")
    ap.add_argument("--grpc-port", type=_port, default=GRPC_PORT, dest="grpc_port",
                    help=f"with --web: port the page streams the recording from "
                         f"(default {GRPC_PORT})")


def _port(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"port {text}: not an integer") from None
    if not 1 <= v <= 65535:
        raise argparse.ArgumentTypeError(f"port {text}: must be 1..65535")
    return v


def has_display() -> bool:
    """A native window can open: not Linux, or an X11 / Wayland display is named."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def web_url(port: int, grpc_port: int) -> str:
    proxy = f"rerun+http://{LOOPBACK}:{grpc_port}/proxy"
    return f"http://{LOOPBACK}:{port}/?url={quote(proxy, safe='')}"


def run(args) -> int:
    path = Path(args.file)
    if not path.is_file():
        return _error(f"{args.file}: no such recording")
    if not is_recording(path):
        return _error(f"{args.file}: not a Rerun recording (.rrd)")
    exe = _rerun_exe()
    if exe is None:
        return _error("the Rerun viewer binary of rerun-sdk is not installed "
                      "(pip install rerun-sdk)")
    if args.web:
        if args.port == args.grpc_port:
            return _error(f"--port and --grpc-port are both {args.port}: give two ports")
        return _serve_web(exe, path, args.port, args.grpc_port)
    if not has_display():
        return _error(f"no display (DISPLAY and WAYLAND_DISPLAY are not set): use "
                      f"python -m plugin view --web {args.file}")
    return subprocess.run([str(exe), "--bind", LOOPBACK, str(path)]).returncode


def is_recording(path: Path) -> bool:
    """A Rerun recording: its file starts with the RRF magic of the .rrd format."""
    try:
        with open(path, "rb") as fh:
            return fh.read(3) == b"RRF"
    except OSError:
        return False


def _error(msg: str) -> int:
    print(f"error: {msg}", file=sys.stderr)
    return 2


def _rerun_exe() -> Path | None:
    """The viewer binary inside rerun-sdk's rerun_cli package (as rerun_cli/__main__.py finds it),
    run directly so that stopping it stops the servers."""
    if os.environ.get("RERUN_CLI_PATH"):
        return Path(os.environ["RERUN_CLI_PATH"])
    import importlib.util
    spec = importlib.util.find_spec("rerun_cli")
    if spec is None or spec.origin is None:
        return None
    here = Path(spec.origin).parent
    suffix = ".exe" if sys.platform.startswith("win") else ""
    cands = [here / "Rerun.app" / "Contents" / "MacOS" / "Rerun"] if sys.platform == "darwin" else []
    cands.append(here / f"rerun{suffix}")
    return next((c for c in cands if c.is_file()), None)


def _port_free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((LOOPBACK, port))
        except OSError:
            return False
    return True


def _listening(port: int) -> bool:
    try:
        with socket.create_connection((LOOPBACK, port), timeout=0.5):
            return True
    except OSError:
        return False


def _child_setup() -> None:   # pragma: no cover - runs in the child before exec
    """Linux: the servers die with this process, whatever ends it."""
    try:
        import ctypes
        ctypes.CDLL(None).prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _serve_web(exe: Path, path: Path, port: int, grpc_port: int) -> int:
    for p, opt in ((port, "--port"), (grpc_port, "--grpc-port")):
        if not _port_free(p):
            return _error(f"port {p} on {LOOPBACK} is in use: choose another with {opt}")
    cmd = [str(exe), "--serve-web", "--bind", LOOPBACK, "--port", str(grpc_port),
           "--web-viewer-port", str(port), str(path)]
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, errors="replace",
                            preexec_fn=_child_setup if sys.platform.startswith("linux") else None)
    problems: list[str] = []
    reader = threading.Thread(target=_relay, args=(proc.stdout, problems), daemon=True)
    reader.start()

    def on_term(signum, frame):
        raise KeyboardInterrupt
    old_term = signal.signal(signal.SIGTERM, on_term)
    old_int = signal.signal(signal.SIGINT, signal.default_int_handler)   # even if started with
    # SIGINT ignored (a background job of a non-interactive shell): Ctrl-C / kill -INT stops it
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        while not (_listening(port) and _listening(grpc_port)):
            if proc.poll() is not None or time.monotonic() > deadline:
                _stop(proc)
                reader.join(timeout=2)
                why = problems[-1] if problems else f"exit status {proc.returncode}"
                print(f"error: the Rerun web viewer did not start: {why}", file=sys.stderr)
                return 1
            time.sleep(0.1)
        print(f"serving {path} to Rerun's web viewer on {LOOPBACK} only (Ctrl-C to stop); "
              f"open in a browser on this machine:\n{web_url(port, grpc_port)}", flush=True)
        rc = proc.wait()
        reader.join(timeout=2)
        if rc != 0:
            why = f": {problems[-1]}" if problems else ""
            print(f"error: the Rerun web viewer stopped (exit status {rc}){why}", file=sys.stderr)
            return 1
        return 0
    except KeyboardInterrupt:
        _stop(proc)
        print("stopped", file=sys.stderr)
        return 0
    finally:
        signal.signal(signal.SIGTERM, old_term)
        signal.signal(signal.SIGINT, old_int)


def _relay(stream, problems: list[str]) -> None:
    """Drop the viewer's banner and info lines; pass its warnings and errors on."""
    for raw in stream:
        line = _ANSI.sub("", raw).strip()
        if re.search(r"\b(WARN|ERROR)\b|^error", line, re.IGNORECASE):
            problems.append(line)
            print(f"rerun: {line}", file=sys.stderr, flush=True)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry (python -m plugin.cli.view), the same as python -m plugin view."""
    ap = argparse.ArgumentParser(prog="python -m plugin view", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    _arguments(ap)
    return run(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
