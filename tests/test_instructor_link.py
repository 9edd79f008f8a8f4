"""The instructor station's link under bad input, signing, the indication stream against the ICD
properties of the same frame, and the stream rates (issue 15).

Real UDP on 127.0.0.1 to the endpoint of an in-process Flight of
scripts/b747p_instructor_session.xml (--model tf) that the test steps frame by frame, so that what
is sent and the frames interleave deterministically. Timings are measured and printed (-s), never
asserted; the stream-rate test asserts rates loosely (they run on the wall clock)."""

from __future__ import annotations

import math
import os
import random
import socket
import statistics
import struct
import subprocess
import time
from pathlib import Path

import pytest

from plugin import instructor as ins
from plugin.app import Flight, FlightOptions

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "b747p_instructor_session.xml"
VENV_PY = ROOT / ".venv" / "bin" / "python"

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("instructor_link")]

FIRE = 26                      # catalogue index of engine-fire
ICD_IND = ("n1", "n2", "egt-degC", "egt-max-degC", "fuel-flow-pph", "oil-pressure-psi",
           "oil-temperature-degC", "oil-quantity-qt", "vibration-n1", "vibration-n2")
MSG_IND = ("n1", "n2", "egt", "egt_max", "fuel_flow", "oil_pressure", "oil_temperature",
           "oil_quantity", "vibration_n1", "vibration_n2")
ICD_ALERTS = tuple(n.replace("_", "-") for n in ins.ALERT_FIELDS)


# ------------------------------------------------------------------------------------ helpers
def open_flight(**kw) -> Flight:
    return Flight.open(SCRIPT, FlightOptions(model="tf", report=lambda m: None,
                                             warn=lambda m: None, **kw))


@pytest.fixture(scope="module")
def flight():
    f = open_flight(instructor="udpin:127.0.0.1:0")
    for _ in range(120):                     # past the first second (the autopilot engages)
        assert f.frame()
    yield f
    f.close()


class Raw:
    """A plain UDP socket speaking our dialect by hand: pack with its own MAVLink, parse what
    comes back datagram by datagram."""

    def __init__(self, port: int, key: bytes | None = None) -> None:
        self.mod = mod = ins.dialect()
        self.dest = ("127.0.0.1", port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 * 1024 * 1024)
        self.sock.setblocking(False)
        self.mav = mod.MAVLink(None, 255, 190)
        self.rx = mod.MAVLink(None, 255, 190)
        self.rx.robust_parsing = True
        self.got: list = []

    def pack(self, msg) -> bytes:
        buf = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        return bytes(buf)

    def send(self, data: bytes) -> None:
        self.sock.sendto(data, self.dest)

    def cmd(self, command: int, params, confirmation: int = 0, target=(1, 1)) -> bytes:
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        return self.pack(self.mod.MAVLink_command_long_message(target[0], target[1], command,
                                                               confirmation, *p))

    def heartbeat(self) -> bytes:
        m = self.mod
        return self.pack(m.MAVLink_heartbeat_message(m.MAV_TYPE_GCS, m.MAV_AUTOPILOT_INVALID,
                                                     0, 0, m.MAV_STATE_ACTIVE, 3))

    def poll(self) -> list:
        out = []
        while True:
            try:
                data = self.sock.recv(65536)
            except (BlockingIOError, InterruptedError):
                break
            ins._reset_parser(self.rx)
            for m in self.rx.parse_buffer(data) or ():
                if m.get_type() != "BAD_DATA":
                    out.append(m)
        self.got.extend(out)
        return out

    def close(self) -> None:
        self.sock.close()


def of(msgs, kind: str) -> list:
    return [m for m in msgs if m.get_type() == kind]


def command(flight, raw: Raw, cmd: int, params, frames: int = 240, data: bytes | None = None):
    """Send one COMMAND_LONG (or given bytes), step frames until its ACK: (ack | None, all
    messages received meanwhile)."""
    raw.send(data if data is not None else raw.cmd(cmd, params))
    seen = []
    for _ in range(frames):
        assert flight.frame()
        got = raw.poll()
        seen += got
        acks = [m for m in of(got, "COMMAND_ACK") if m.command == cmd]
        if acks:
            for _ in range(3):                  # what the same frame sent after the ACK
                assert flight.frame()
                seen += raw.poll()
            return acks[0], seen
    return None, seen


def active(flight) -> list[dict]:
    return [dict(a) for a in flight.prop.bus.active]


def no_malfunction(flight) -> bool:
    return all(not a for a in flight.prop.bus.active) and not any(flight.prop.bus.masks)


# ------------------------------------------------------------------------------------ 1. bad input
def _frame_bytes(raw: Raw, rng: random.Random) -> bytes:
    """A harmless well-formed frame to damage (its damaged forms never do anything)."""
    m = raw.mod
    k = rng.randrange(3)
    if k == 0:
        return raw.heartbeat()
    if k == 1:
        return raw.pack(m.MAVLink_param_request_list_message(1, 1))
    return raw.cmd(9999, (1, 2, 3, 4, 5, 6, 7))


def _unknown_msg(raw: Raw, msg_id: int, payload: bytes) -> bytes:
    """A MAVLink 2 frame of a message id outside the dialect, with a CRC computed (crc_extra 0)."""
    from pymavlink.generator.mavcrc import x25crc
    seq = raw.mav.seq
    raw.mav.seq = (seq + 1) % 256
    hdr = struct.pack("<BBBBBBBHB", 0xFD, len(payload), 0, 0, seq, 255, 190,
                      msg_id & 0xFFFF, msg_id >> 16)
    crc = x25crc(hdr[1:] + payload)
    crc.accumulate(bytes([0]))
    return hdr + payload + struct.pack("<H", crc.crc)


# (command, params) that must each be refused (DENIED or UNSUPPORTED), nothing applied
NAN, INF = math.nan, math.inf
REFUSED = [
    (31050, (7, FIRE, 1, 1, 0, 0)), (31050, (NAN, FIRE, 1, 1, 0, 0)),
    (31050, (INF, FIRE, 1, 1, 0, 0)), (31050, (-INF, FIRE, 1, 1, 0, 0)),
    (31050, (2.5, FIRE, 1, 1, 0, 0)), (31050, (-1, FIRE, 1, 1, 0, 0)),
    (31050, (1, 999, 1, 1, 0, 0)), (31050, (1, NAN, 1, 1, 0, 0)), (31050, (1, -INF, 1, 1, 0, 0)),
    (31050, (1, FIRE, 5, 1, 0, 0)), (31050, (1, FIRE, NAN, 1, 0, 0)),
    (31050, (1, FIRE, INF, 1, 0, 0)),
    (31050, (1, FIRE, 1, 2, 0, 0)), (31050, (1, FIRE, 1, NAN, 0, 0)),
    (31050, (1, FIRE, 1, INF, 0, 0)), (31050, (1, FIRE, 1, -INF, 0, 0)),
    (31050, (1, FIRE, 1, -0.5, 0, 0)),
    (31050, (1, FIRE, 1, 1, -1, 0)), (31050, (1, FIRE, 1, 1, NAN, 0)),
    (31050, (1, FIRE, 1, 1, INF, 0)), (31050, (1, FIRE, 1, 1, 0, -2)),
    (31050, (1, FIRE, 1, 1, 0, NAN)), (31050, (1, FIRE, 1, 1, 1e6, 0)),
    (31050, (1, 33, 1, 9, 0, 0)),                      # sensor-egt: mode 9 is not a mode
    (420, (NAN, 1, 1)), (420, (101, NAN, 1)), (420, (101, 1, INF)), (420, (101, 1, 7)),
    (420, (999, 1, 1)), (420, (101, 9, 1)),
    (512, (NAN, -1)), (512, (44000, 999)), (512, (44000, NAN)), (512, (44001, 7)),
    (512, (12345, 0)),
    (511, (NAN, 100000)), (511, (44001, NAN)), (511, (44001, 5)), (511, (33, 100000)),
    (193, (NAN,)), (193, (0.5,)), (193, (2,)), (193, (-INF,)),
    (9999, (1,)), (0, (NAN,)), (65535, (INF,)), (31051, (1, FIRE, 1, 1)), (400, (1,)),
]


def bad_datagrams(raw: Raw, n: int, seed: int = 15):
    """n datagrams (deterministic): (kind, bytes, command id or None) in a random order."""
    rng = random.Random(seed)
    out = []
    tag = 0
    kinds = ("random", "truncated", "corrupt", "length", "command", "command_int", "not_for_us",
             "unhandled", "unknown_id")
    weights = (30, 15, 15, 10, 20, 3, 2, 3, 2)
    for _ in range(n):
        kind = rng.choices(kinds, weights)[0]
        cmd = None
        if kind == "random":
            data = rng.randbytes(rng.randrange(0, 301))
        elif kind == "truncated":
            full = _frame_bytes(raw, rng)
            data = full[:rng.randrange(1, len(full))]
        elif kind == "corrupt":
            b = bytearray(_frame_bytes(raw, rng))
            k = rng.randrange(1, len(b))
            b[k] ^= rng.randrange(1, 256)
            data = bytes(b)
        elif kind == "length":
            b = bytearray(_frame_bytes(raw, rng))
            b[1] = (b[1] + rng.randrange(1, 256)) % 256
            data = bytes(b)
        elif kind in ("command", "not_for_us"):
            cmd, params = rng.choice(REFUSED)
            tag += 1
            p = list(params) + [0.0] * (7 - len(params))
            p[6] = float(tag)                         # param7: the command's tag
            data = raw.cmd(cmd, p, target=(1, 1) if kind == "command" else (7, 1))
            if kind == "not_for_us":
                cmd = None
        elif kind == "command_int":
            cmd = 31050
            tag += 1
            data = raw.pack(raw.mod.MAVLink_command_int_message(
                1, 1, 0, cmd, 0, 0, NAN, FIRE, 1, 1, 0, 0, tag))
        elif kind == "unhandled":
            m = raw.mod
            data = raw.pack(rng.choice((m.MAVLink_param_request_list_message(1, 1),
                                        m.MAVLink_system_time_message(1, 2),
                                        m.MAVLink_ping_message(1, 2, 0, 0))))
        else:
            data = _unknown_msg(raw, rng.choice((60000, 16000000)),
                                rng.randbytes(rng.randrange(1, 40)))
        out.append((kind, data, cmd))
    return out


def test_bad_input_paced_then_blast(flight):
    assert no_malfunction(flight), "the shared flight starts clean"
    link = flight.link
    raw = Raw(link.port)
    c = link.counters
    before = dict(vars(c))
    grams = bad_datagrams(raw, 10_000)
    sent_cmds: dict[int, int] = {}
    for _kind, _data, cmd in grams:
        if cmd is not None:
            sent_cmds[cmd] = sent_cmds.get(cmd, 0) + 1
    n_kind = {k: sum(1 for g in grams if g[0] == k) for k in {g[0] for g in grams}}
    print(f"\nbad input: {n_kind}, {sum(sent_cmds.values())} commands to acknowledge")

    # idle frames: the frame's cost without a flood
    idle = []
    for _ in range(300):
        assert flight.frame()
        idle.append(flight.last_cost.plugin_s)
        raw.poll()

    # paced: 20 datagrams per frame
    flood = []
    t0, frames0 = flight.t_s, flight.frames
    for k in range(0, len(grams), 20):
        for _kind, data, _cmd in grams[k:k + 20]:
            raw.send(data)
        assert flight.frame()
        flood.append(flight.last_cost.plugin_s)
        raw.poll()
    acks = lambda: of(raw.got, "COMMAND_ACK")                       # noqa: E731
    for _ in range(3000):                     # until every command is answered
        if len(acks()) >= sum(sent_cmds.values()):
            break
        assert flight.frame()
        raw.poll()
    for _ in range(60):                       # and any ACK too many would have come
        assert flight.frame()
        raw.poll()
    assert flight.t_s > t0 + 500 * flight.dt_s * 0.99 and flight.frames > frames0 + 500

    got_cmds: dict[int, int] = {}
    for a in acks():
        got_cmds[a.command] = got_cmds.get(a.command, 0) + 1
    assert got_cmds == sent_cmds, "exactly one COMMAND_ACK per well-formed command"
    results = {a.result for a in acks()}
    assert results <= {ins.DENIED, ins.UNSUPPORTED}, results
    assert no_malfunction(flight), active(flight)
    assert not flight.frozen
    d = {k: v - before[k] for k, v in vars(c).items()}
    print(f"counters (paced): {d}")
    nonempty_bad = sum(1 for kind, data, _ in grams
                       if kind in ("random", "truncated", "corrupt", "length") and data)
    assert d["datagrams"] == len(grams)
    assert d["dropped"] == 0
    assert d["accepted"] == 0
    assert d["refused"] == sum(sent_cmds.values())
    assert d["not_for_us"] == n_kind.get("not_for_us", 0)
    # a damaged frame whose id bytes now name no message of the dialect cannot have its CRC
    # checked (no CRC_EXTRA): pymavlink says UNKNOWN, counted as unknown, never handled
    assert d["unknown"] >= n_kind.get("unknown_id", 0)
    assert d["messages"] == (sum(sent_cmds.values()) + n_kind.get("not_for_us", 0)
                             + n_kind.get("unhandled", 0))
    assert d["bad"] + d["unknown"] - n_kind.get("unknown_id", 0) >= nonempty_bad, \
        "each damaged datagram is counted (bad, or unknown)"
    assert d["unsigned"] == d["bad_signature"] == 0

    med_idle, med_flood = statistics.median(idle), statistics.median(flood)
    print(f"median plugin_s: idle {med_idle * 1e3:.3f} ms, paced flood (20/frame) "
          f"{med_flood * 1e3:.3f} ms, ratio {med_flood / med_idle:.2f}")

    # blast: 10,000 datagrams of random bytes as fast as possible between two frames
    rng = random.Random(1515)
    before = dict(vars(c))
    t_send = time.perf_counter()
    lost_send = 0
    for _ in range(10_000):
        try:
            raw.send(rng.randbytes(rng.randrange(0, 301)))
        except OSError:
            lost_send += 1
    t_send = time.perf_counter() - t_send
    t1 = flight.t_s
    for _ in range(600):
        assert flight.frame()
        raw.poll()
    assert flight.t_s > t1 + 599 * flight.dt_s
    d = {k: v - before[k] for k, v in vars(c).items()}
    print(f"blast: sent in {t_send * 1e3:.0f} ms ({lost_send} refused by the kernel), "
          f"endpoint counters {d}")
    assert d["datagrams"] > 0 and d["bad"] > 0 and d["messages"] == 0
    assert no_malfunction(flight)
    ok = Raw(link.port)
    ack, _ = command(flight, ok, 512, (44000, 5))
    assert ack is not None and ack.result == ins.ACCEPTED
    ack, _ = command(flight, ok, 31050, (4, FIRE, 1, 1, 0, 0))
    assert ack is not None and ack.result == ins.ACCEPTED
    assert "engine-fire" in flight.prop.bus.active[3]
    ack, _ = command(flight, ok, 31050, (0, 0, 2))
    assert ack is not None and ack.result == ins.ACCEPTED
    for _ in range(3):
        flight.frame()
    assert no_malfunction(flight)
    raw.close()
    ok.close()


def test_truncated_datagrams_are_counted(flight):
    """A MAVLink frame cut short is bad input (Counters.bad: 'truncated')."""
    raw = Raw(flight.link.port)
    full = raw.heartbeat()
    before = flight.link.counters.bad
    for n in (1, 5, len(full) - 1):
        raw.send(full[:n])
    for _ in range(5):
        flight.frame()
    assert flight.link.counters.bad - before >= 3
    raw.close()


# ------------------------------------------------------------------------------------ 2. signing
def test_signing(tmp_path):
    keyf = tmp_path / "key.txt"
    keyf.write_text("correct-horse-battery-staple\n")
    wrongf = tmp_path / "wrong.txt"
    wrongf.write_text("incorrect-mule\n")
    f = open_flight(instructor="udpin:127.0.0.1:0", instructor_key=str(keyf))
    try:
        link = f.link
        assert link.key is not None
        c = link.counters
        good = Raw(link.port)
        ins._setup_signing(good.mav.signing, ins.load_key(keyf), 7, None)
        unsigned = Raw(link.port)
        wrong = Raw(link.port)
        ins._setup_signing(wrong.mav.signing, ins.load_key(wrongf), 9, None)

        # the right key: ACCEPTED
        ack, _ = command(f, good, 31050, (3, FIRE, 1, 1, 0, 0))
        assert ack is not None and ack.result == ins.ACCEPTED
        assert "engine-fire" in f.prop.bus.active[2]
        ack, _ = command(f, good, 31050, (0, 0, 2))
        assert ack is not None and ack.result == ins.ACCEPTED
        f.frame()
        assert no_malfunction(f)

        # unsigned, and signed with a wrong passphrase: no ACK, no effect, counted
        u0, b0 = c.unsigned, c.bad_signature
        ack, seen = command(f, unsigned, 31050, (2, FIRE, 1, 1, 0, 0), frames=120)
        assert ack is None and not of(seen, "COMMAND_ACK")
        assert no_malfunction(f)
        assert c.unsigned == u0 + 1 and c.bad_signature == b0
        ack, seen = command(f, wrong, 31050, (2, FIRE, 1, 1, 0, 0), frames=120)
        assert ack is None and not of(seen, "COMMAND_ACK")
        assert no_malfunction(f)
        assert c.bad_signature == b0 + 1 and c.unsigned == u0 + 1

        # the right key still works after the forgery (its stream's timestamp was not taken)
        good.mav.signing.timestamp = max(good.mav.signing.timestamp, ins.signing_now())
        insert = good.cmd(31050, (1, FIRE, 1, 1, 0, 0))          # captured signed bytes
        assert insert[2] & 1, "signed"
        ack, _ = command(f, good, 31050, (), data=insert)
        assert ack is not None and ack.result == ins.ACCEPTED
        assert "engine-fire" in f.prop.bus.active[0]
        good.mav.signing.timestamp = max(good.mav.signing.timestamp, ins.signing_now())
        ack, _ = command(f, good, 31050, (1, FIRE, 0, 0, 0, 0))  # a fresh signed clear
        assert ack is not None and ack.result == ins.ACCEPTED
        for _ in range(3):
            f.frame()
        assert no_malfunction(f)
        b1 = c.bad_signature
        ack, seen = command(f, good, 31050, (), data=insert, frames=120)   # the replay
        assert ack is None and not of(seen, "COMMAND_ACK"), "a replay is not answered"
        assert no_malfunction(f), "a replay does nothing"
        assert c.bad_signature == b1 + 1

        # an unsigned HEARTBEAT makes its sender a peer: it is shown the streams
        hb = Raw(link.port)
        hb.send(hb.heartbeat())
        end = time.monotonic() + 1.5
        while time.monotonic() < end and not of(hb.got, "ENGINE_INDICATION"):
            f.frame()
            hb.poll()
            time.sleep(0.002)
        inds = of(hb.got, "ENGINE_INDICATION")
        assert inds and {m.instance for m in inds} <= {1, 2, 3, 4}
        for r in (good, unsigned, wrong, hb):
            r.close()
    finally:
        f.close()


def _fly(*args):
    return subprocess.run([str(VENV_PY), "-m", "plugin", "fly", str(SCRIPT.relative_to(ROOT)),
                           *args], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)))


def test_non_loopback_needs_a_key(tmp_path):
    t0 = time.perf_counter()
    p = _fly("--model", "tf", "--instructor", "udpin:0.0.0.0:14560")
    dt = time.perf_counter() - t0
    print(f"\nnon-loopback without a key: exit {p.returncode} after {dt:.2f} s: "
          f"{p.stderr.strip()[-200:]}")
    assert p.returncode == 2
    assert "signing" in p.stderr and "--instructor-key" in p.stderr
    assert "instructor station: listening" not in p.stderr    # refused before opening, ...
    assert not p.stdout.strip()                                # ... and before flying
    p = _fly("--model", "tf", "--instructor", "udpin:0.0.0.0:14560",
             "--instructor-key", str(tmp_path / "missing.key"))
    print(f"missing key file: exit {p.returncode}: {p.stderr.strip()[-200:]}")
    assert p.returncode == 2
    assert "missing.key" in p.stderr and "instructor station: listening" not in p.stderr
    assert not p.stdout.strip()


# ------------------------------------------------------------------------------------ 3. ICD
def _props(flight) -> list[dict]:
    fdm = flight.bridge.fdm
    out = []
    for i in range(flight.prop.n):
        e = f"propulsion/engine[{i}]/"
        d = {n: fdm[e + "indicated/" + n] for n in ICD_IND}
        d.update({"alert/" + n: fdm[e + "alert/" + n] for n in ICD_ALERTS})
        d["phase"] = fdm[e + "phase"]
        d["malfunctions-active"] = fdm[e + "malfunctions-active"]
        d["invalid"] = flight.prop.systems[i].indicated.invalid_mask & 0xFF
        out.append(d)
    return out


def test_indication_matches_icd(flight):
    raw = Raw(flight.link.port)
    ack, _ = command(flight, raw, 31050, (3, FIRE, 1, 1, 0, 0))
    assert ack is not None and ack.result == ins.ACCEPTED
    ack, _ = command(flight, raw, 31050, (2, 33, 1, 1, 0, 0))       # sensor-egt mode 1: off
    assert ack is not None and ack.result == ins.ACCEPTED
    for _ in range(1200):                          # the fire detected, the EGT blanked
        assert flight.frame()
        s = flight.prop.systems
        if s[2].alerts.fire and s[1].indicated.invalid_mask & 4:
            break
    assert flight.prop.systems[2].alerts.fire, "engine 3's fire detected"
    raw.poll()
    raw.got.clear()
    by_ms: dict[int, list[dict]] = {}
    end = time.monotonic() + 2.5
    while time.monotonic() < end:
        assert flight.frame()
        by_ms[ins._ms(flight.last_t_s)] = _props(flight)
        raw.poll()
        time.sleep(0.002)
    for _ in range(3):
        flight.frame()
        raw.poll()
    inds = of(raw.got, "ENGINE_INDICATION")
    print(f"\n{len(inds)} ENGINE_INDICATION over {len(by_ms)} frames")
    assert len(inds) >= 4 * 4
    assert {m.instance for m in inds} == {1, 2, 3, 4}
    matched = 0
    for m in inds:
        if m.time_boot_ms not in by_ms:
            continue
        matched += 1
        p = by_ms[m.time_boot_ms][m.instance - 1]
        for icd, field in zip(ICD_IND, MSG_IND):
            assert getattr(m, field) == pytest.approx(p[icd], rel=1e-5, abs=1e-3), \
                (m.instance, icd)
        alerts = sum(1 << k for k, n in enumerate(ICD_ALERTS) if p["alert/" + n] >= 0.5)
        assert m.alerts == alerts, (m.instance, m.alerts, alerts)
        assert m.phase == int(p["phase"])
        assert m.malfunctions == int(p["malfunctions-active"])
        assert m.invalid == p["invalid"]
        if m.instance == 3:
            assert m.alerts & 512 and m.malfunctions >> FIRE & 1
        if m.instance == 2:
            assert m.invalid & 4 and m.malfunctions >> 33 & 1
        if m.instance in (1, 4):
            assert m.malfunctions == 0
    print(f"{matched} matched a frame's properties by time_boot_ms")
    assert matched >= len(inds) - 4 * 2, "the messages carry the times of frames flown"
    ack, _ = command(flight, raw, 31050, (0, 0, 2))
    assert ack is not None and ack.result == ins.ACCEPTED
    for _ in range(3):
        flight.frame()
    assert no_malfunction(flight)
    raw.close()


# ------------------------------------------------------------------------------------ 4. rates
def _count(flight, raw: Raw, seconds: float) -> dict[int, int]:
    raw.got.clear()
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        assert flight.frame()
        raw.poll()
        time.sleep(0.002)
    n = {i: 0 for i in (1, 2, 3, 4)}
    for m in of(raw.got, "ENGINE_INDICATION"):
        n[m.instance] += 1
    return n


def _settle(flight, raw: Raw) -> None:
    for _ in range(5):
        flight.frame()
        raw.poll()


def test_stream_rates_and_requests(flight):
    raw = Raw(flight.link.port)
    raw.send(raw.heartbeat())
    _settle(flight, raw)
    W = 2.0
    base = _count(flight, raw, W)
    ack, _ = command(flight, raw, 511, (44001, 100_000))
    assert ack is not None and ack.result == ins.ACCEPTED
    _settle(flight, raw)
    fast = _count(flight, raw, W)
    ack, _ = command(flight, raw, 511, (44001, -1))
    assert ack is not None and ack.result == ins.ACCEPTED
    _settle(flight, raw)
    off = _count(flight, raw, W)
    ack, _ = command(flight, raw, 511, (44001, 0))
    assert ack is not None and ack.result == ins.ACCEPTED
    _settle(flight, raw)
    back = _count(flight, raw, W)
    print(f"\nENGINE_INDICATION per engine in {W:.0f} s: default {base}, 100 ms {fast}, "
          f"-1 {off}, 0 {back}")
    for i in (1, 2, 3, 4):
        assert 0.6 * 4 * W <= base[i] <= 4 * W + 1
        assert 0.6 * 10 * W <= fast[i] <= 10 * W + 1 and fast[i] > 1.8 * base[i]
        assert off[i] == 0
        assert 0.6 * 4 * W <= back[i] <= 4 * W + 1

    ack, _ = command(flight, raw, 511, (30, 100_000))           # ATTITUDE: not ours to stream
    assert ack is not None and ack.result == ins.UNSUPPORTED

    ack, seen = command(flight, raw, 512, (44000, -1))
    assert ack is not None and ack.result == ins.ACCEPTED
    info = of(seen, "ENGINE_MALFUNCTION_INFO")
    assert len(info) == 39 and sorted(m.index for m in info) == list(range(39))
    assert {m.count for m in info} == {39}
    assert info[FIRE].id == "engine-fire" and info[33].id == "sensor-egt"
    ack, seen = command(flight, raw, 512, (44000, 5))
    assert ack is not None and ack.result == ins.ACCEPTED
    info = of(seen, "ENGINE_MALFUNCTION_INFO")
    assert [m.index for m in info] == [5]
    ack, seen = command(flight, raw, 512, (44000, 99))
    assert ack is not None and ack.result == ins.DENIED and ack.result_param2 == ins.DENIED_INDEX
    assert not of(seen, "ENGINE_MALFUNCTION_INFO")
    raw.close()


# ------------------------------------------------------------------------------------ 5. fairness
def test_a_flood_from_one_station_does_not_starve_another():
    """A real-time flight (the link is served in the time the frame would sleep): 3,000
    well-formed commands (each refused) queued at once by one station; a second station's
    command is answered within half a second, long before the flood is worked off (each sender has
    its own queue, served round-robin), and every one of the flood is answered in the end."""
    f = open_flight(instructor="udpin:127.0.0.1:0", realtime=True)
    flooder, other = Raw(f.link.port), Raw(f.link.port)
    try:
        for _ in range(12):
            assert f.frame()
        for k in range(3000):
            flooder.send(flooder.cmd(ins.CMD_ENGINE_MALFUNCTION, (7, FIRE, 1, 1.0, 0, 0, k)))
        # sending took this thread's time: the flight first catches up with the wall clock
        # (frames flat out, the link within their budgets), then waits again, serving the link
        ack, _ = command(f, other, ins.CMD_REQUEST_MESSAGE, (0, 0), frames=60)
        answered = len(of(flooder.poll() + flooder.got, "COMMAND_ACK"))
        print(f"the other station answered with {answered} of 3000 flood commands answered")
        assert ack is not None and ack.result == ins.ACCEPTED
        assert answered < 2900, f"{answered} of the flood answered before the other station"
        for _ in range(1200):                   # the flood is worked off, each one answered
            assert f.frame()
            flooder.poll()
            if len(of(flooder.got, "COMMAND_ACK")) >= 3000:
                break
        acks = of(flooder.got, "COMMAND_ACK")
        assert len(acks) == 3000 and {a.result for a in acks} == {ins.DENIED}
        assert not any(active(f))
    finally:
        flooder.close()
        other.close()
        f.close()


# ------------------------------------------------------------------------------------ 6. limits
def test_one_station_s_rate_is_its_own(flight):
    """SET_MESSAGE_INTERVAL -1 from one station stops its stream only."""
    quiet, other = Raw(flight.link.port), Raw(flight.link.port)
    try:
        for r in (quiet, other):
            r.send(r.heartbeat())
        _settle(flight, quiet)
        ack, _ = command(flight, quiet, 511, (44001, -1))
        assert ack is not None and ack.result == ins.ACCEPTED
        _settle(flight, quiet)
        quiet.got.clear()
        other.got.clear()
        end = time.monotonic() + 1.5
        while time.monotonic() < end:
            assert flight.frame()
            quiet.poll()
            other.poll()
            time.sleep(0.002)
        assert not of(quiet.got, "ENGINE_INDICATION")
        assert len(of(other.got, "ENGINE_INDICATION")) >= 4 * 4
    finally:
        quiet.close()
        other.close()


def test_a_datagram_packed_with_commands_is_cut(flight):
    """93 commands in one datagram: 4 are handled (and answered), the rest dropped and
    counted; the whole catalogue asked for twice within a second: the second time
    TEMPORARILY_REJECTED, and a repeated request waiting in the same frame is answered once."""
    raw = Raw(flight.link.port)
    try:
        dropped = flight.link.counters.dropped
        raw.send(b"".join(raw.cmd(ins.CMD_ENGINE_MALFUNCTION, (7, FIRE, 1, 1.0, 0, 0, k))
                          for k in range(93)))
        for _ in range(10):
            assert flight.frame()
            raw.poll()
        acks = of(raw.got, "COMMAND_ACK")
        assert len(acks) == ins.MAX_MESSAGES_PER_DATAGRAM
        assert flight.link.counters.dropped == dropped + 1
        raw.got.clear()
        two = raw.cmd(512, (ins.MSG_MALFUNCTION_INFO, -1)) + raw.cmd(512, (ins.MSG_ENGINE_INDICATION,
                                                                            0))
        raw.send(two)
        raw.send(raw.cmd(512, (ins.MSG_ENGINE_INDICATION, 0)))      # the same, waiting: once
        raw.send(raw.cmd(512, (ins.MSG_MALFUNCTION_INFO, -1)))      # too soon
        for _ in range(10):
            assert flight.frame()
            raw.poll()
        results = sorted(a.result for a in of(raw.got, "COMMAND_ACK"))
        assert results == [ins.ACCEPTED, ins.ACCEPTED, ins.ACCEPTED, 1]
        assert len(of(raw.got, "ENGINE_MALFUNCTION_INFO")) == 39
        assert len(of(raw.got, "ENGINE_INDICATION")) <= 4 + 4 * 2    # once, plus the stream
    finally:
        raw.close()


def test_events_said_while_frozen_reach_the_recording_and_the_end(tmp_path):
    """Commands during a freeze are recorded while it holds, and those of the last moments
    when the flight closes: nothing the instructor did is lost."""
    from plugin.telemetry import RecordingSink
    f = open_flight(instructor="udpin:127.0.0.1:0")
    seen = []

    class Catch(RecordingSink):
        def held_events(self, flight, events):
            seen.extend(events)
            super().held_events(flight, events)
    f.add_sink(Catch(tmp_path / "x.rrd", f.prop.n))
    raw = Raw(f.link.port)
    try:
        for _ in range(5):
            assert f.frame()
        ack, _ = command(f, raw, ins.CMD_DO_PAUSE_CONTINUE, (0,))
        assert ack is not None and ack.result == ins.ACCEPTED and f.frozen
        ack, _ = command(f, raw, ins.CMD_ENGINE_MALFUNCTION, (3, FIRE, 1, 1.0, 0, 0))
        assert ack is not None and ack.result == ins.ACCEPTED
        assert any("MAV_CMD_ENGINE_MALFUNCTION" in text and "ACCEPTED" in text
                   for _, text in seen)           # recorded while still frozen
        raw.send(raw.cmd(ins.CMD_ENGINE_MALFUNCTION, (7, FIRE, 1, 1.0)))
        f.link.receive(f)                         # handled, then the flight ends at once
    finally:
        raw.close()
        f.close()
    assert any("DENIED" in text for _, text in seen)
