"""python -m plugin view: the web mode serves a real recording on loopback only; without a display
the native mode says so in one line; a missing file is one line and exit status 2."""

from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from plugin.cli import view


def _parser():
    ap = argparse.ArgumentParser(prog="python -m plugin")
    view.add_parser(ap.add_subparsers(dest="command", required=True))
    return ap


def _run(argv):
    args = _parser().parse_args(argv)
    return args.func(args)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _small_rrd(path: Path) -> Path:
    import rerun as rr
    rec = rr.RecordingStream("test_view")
    rec.save(str(path))
    for i in range(20):
        rec.set_time("time_s", duration=0.1 * i)
        rec.log("engine/0/n1_pct", rr.Scalars(20.0 + i))
    rec.flush()
    rec.disconnect()
    assert path.stat().st_size > 0
    return path


def _listeners(port: int) -> list[str]:
    """Local addresses (hex, as /proc/net/tcp{,6} writes them) listening on a port."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            addr, hexport = fields[1].rsplit(":", 1)
            if fields[3] == "0A" and int(hexport, 16) == port:   # 0A: LISTEN
                found.append(addr)
    return found


LOOPBACK4 = "0100007F"                              # 127.0.0.1
LOOPBACK6 = "00000000000000000000000001000000"       # ::1


def test_missing_file_is_one_line(capsys, tmp_path):
    assert _run(["view", str(tmp_path / "nope.rrd")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nope.rrd" in err


def test_no_display_says_use_web(capsys, tmp_path, monkeypatch):
    rrd = tmp_path / "x.rrd"
    rrd = _small_rrd(rrd)
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert _run(["view", str(rrd)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no display" in err and "--web" in err


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/net/tcp")
def test_web_serves_on_loopback_only(tmp_path):
    rrd = _small_rrd(tmp_path / "small.rrd")
    port, grpc_port = _free_port(), _free_port()
    while grpc_port == port:
        grpc_port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "plugin", "view", "--web", str(rrd),
                             "--port", str(port), "--grpc-port", str(grpc_port)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tmp_path, start_new_session=True)
    try:
        out_lines = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            out_lines.append(line.strip())
            if line.startswith("http://"):
                break
        assert proc.poll() is None, proc.stderr.read()
        url = out_lines[-1]
        assert url == view.web_url(port, grpc_port)
        assert url.startswith(f"http://127.0.0.1:{port}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A"
                              f"{grpc_port}%2Fproxy")
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=10) as r:
            assert r.status == 200
            assert b"<html" in r.read().lower()
        for p in (port, grpc_port):
            addrs = _listeners(p)
            assert addrs, f"nothing listens on port {p}"
            assert set(addrs) <= {LOOPBACK4, LOOPBACK6}, f"port {p} listens beyond loopback: {addrs}"
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGINT)         # what Ctrl-C does
        try:
            rc = proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            raise
        err = proc.stderr.read()
        proc.stdout.close()
        proc.stderr.close()
    assert rc == 0, err
    assert not _listeners(port) and not _listeners(grpc_port)


def test_a_file_that_is_not_a_recording_is_one_line(tmp_path, capsys):
    other = tmp_path / "script.xml"
    other.write_text("<runscript/>")
    assert _run(["view", "--web", str(other)]) == 2
    err = capsys.readouterr().err
    assert "not a Rerun recording" in err and len(err.strip().splitlines()) == 1
