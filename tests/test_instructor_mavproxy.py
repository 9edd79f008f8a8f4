"""MAVProxy, a real third-party ground station, as the instructor's client (its commands as the
README gives them): INJECT_FAILURE and our command 31050 by number, unsigned and signed with
`signing setup PASSPHRASE` against `fly --instructor-key` on a file holding that passphrase.
MAVProxy is installed by scripts/dev.py test (without its GUI dependencies)."""

import os
import re
import select
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "b747p_instructor_session.xml"
MAVPROXY = shutil.which("mavproxy.py", path=str(Path(sys.executable).parent)) \
    or shutil.which("mavproxy.py")

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(MAVPROXY is None, reason="MAVProxy is not installed "
                                 "(python3 scripts/dev.py test installs it)")]


def _fly(tmp_path, *extra):
    p = subprocess.Popen([sys.executable, "-m", "plugin", "fly", str(SCRIPT), "--instructor",
                          "udpin:127.0.0.1:0", "--realtime", "--model", "tf", "--no-rerun",
                          *extra], cwd=ROOT, stderr=subprocess.PIPE,
                         stdout=subprocess.PIPE, text=True)
    end = time.monotonic() + 120
    for line in p.stderr:
        m = re.search(r"listening on udpin:127\.0\.0\.1:(\d+)", line)
        if m:
            return p, int(m.group(1))
        assert time.monotonic() < end
    p.kill()
    raise AssertionError(f"no endpoint: {p.communicate()}")


def _mavproxy(tmp_path, port: int, cmds: str, until: tuple, wait_s: float = 20.0) -> str:
    """MAVProxy non-interactive with --cmd; its output once every text of `until` is there (or
    after wait_s)."""
    home = tmp_path / "home"
    home.mkdir(exist_ok=True)
    env = dict(os.environ, HOME=str(home), PYTHONUNBUFFERED="1")
    p = subprocess.Popen([MAVPROXY, f"--master=udpout:127.0.0.1:{port}", "--non-interactive",
                          "--no-state", "--target-system=1", "--target-component=1",
                          f"--cmd={cmds}"], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT)
    fd = p.stdout.fileno()
    out = b""
    end = time.monotonic() + wait_s
    while time.monotonic() < end and not all(u.encode() in out for u in until):
        r, _, _ = select.select([fd], [], [], 0.2)
        if r:
            chunk = os.read(fd, 65536)
            if not chunk:
                break
            out += chunk
    p.kill()
    p.wait()
    return out.decode("utf-8", "replace")


def _stop(p) -> str:
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode in (0, 130), err
    return out + err


def test_mavproxy_injects_through_the_standard_command_and_ours(tmp_path):
    p, port = _fly(tmp_path)
    try:
        out = _mavproxy(tmp_path, port, "long MAV_CMD_INJECT_FAILURE 101 1 2; "
                        "long 31050 3 26 1 1 0 0 0; long 31050 7 26 1 1 0 0 0",
                        ("INJECT_FAILURE: ACCEPTED", "result : 2", "AP: ENG3 FIRE"))
    finally:
        err = _stop(p)
    assert "Got COMMAND_ACK: INJECT_FAILURE: ACCEPTED" in out, out
    assert re.search(r"COMMAND_ACK \{command : 31050, result : 0", out), out
    assert re.search(r"COMMAND_ACK \{command : 31050, result : 2, progress : 0, "
                     r"result_param2 : 1", out), out          # engine 7: DENIED, reason engine
    assert "AP: DENIED: engine 7" in out
    assert "AP: ENG3 FIRE" in out and "AP: ENG2 flameout INSERTED 1" in out
    assert "engine 1: malfunction flameout inserted" in err
    assert "engine 2: malfunction engine-fire inserted" in err


def test_mavproxy_signing_setup_matches_the_key_file(tmp_path):
    key = tmp_path / "key.txt"
    key.write_text("instructorpass1\n")
    p, port = _fly(tmp_path, "--instructor-key", str(key))
    try:
        unsigned = _mavproxy(tmp_path, port, "long 31050 2 26 1 1 0 0 0", ("never",), 8.0)
        signed = _mavproxy(tmp_path, port, "signing setup instructorpass1; "
                           "long 31050 3 26 1 1 0 0 0", ("AP: ENG3 FIRE",))
    finally:
        err = _stop(p)
    assert "Detected vehicle 1:1" in unsigned          # its heartbeats come through
    assert "COMMAND_ACK" not in unsigned
    assert re.search(r"COMMAND_ACK \{command : 31050, result : 0", signed), signed
    assert "engine 2: malfunction engine-fire inserted" in err
    assert "engine 1: malfunction engine-fire" not in err
    m = re.search(r"instructor link .*unsigned (\d+)", err)    # fly's summary
    assert m and int(m.group(1)) >= 1, err
