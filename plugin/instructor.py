"""MAVLink adapter: the instructor station's endpoint in the frame, and the instructor client.

The only module besides bridge.py and telemetry.py that touches the outside world (it alone imports
pymavlink). MAVLink is spoken with pymavlink's own codec (the `MAVLink` class of a dialect module
that pymavlink's generator makes from `dialects/propulsion.xml`, which includes common.xml) over a
plain UDP socket of our own, so that each datagram's sender is known: an ACK goes to the address
that sent the command, the streams to every peer heard, and one peer's flood is queued apart from
the others'. What pymavlink and MAVProxy do on a link is in ../shared/reference/mavlink.md.

The endpoint (`Endpoint`), once per frame, never waiting for the network:
  receive(flight)   drain the socket into per-peer queues, then handle queued datagrams round-robin
                    across peers within a time budget: commands checked, given to the malfunction
                    bus (their effect starts in the next engine step) or refused, each answered
                    by a COMMAND_ACK to its sender at once; freeze and continue
  serve_until(...)  in a real-time flight, the same in the time the frame would sleep
  (receive also sends the heartbeat at 1 Hz: it goes on while the simulation is frozen)
  send(flight)      after the engine step: ENGINE_INDICATION (4 Hz per engine)
                    and EFI_STATUS (1 Hz per engine; rates per station) of this frame, answers to
                    requests, a STATUSTEXT for every insertion, clearance and alert
Link rates run on the wall clock (a heartbeat is a network rate), the messages carry the
simulation time of their frame.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import io
import ipaddress
import math
import os
import random
import select
import shutil
import socket
import sys
import tempfile
import time
from collections import deque
from pathlib import Path
from typing import NamedTuple

from .malfunctions import Command, Catalogue, SENSOR_MODES

DIALECT_XML = Path(__file__).resolve().parent / "dialects" / "propulsion.xml"
DEFAULT_URL = "udpin:127.0.0.1:14560"
DEFAULT_CONNECT = "udpout:127.0.0.1:14560"

# the vehicle's identity, as MAVProxy adopts a target (reference/mavlink.md "Endpoints")
SYSID, COMPID = 1, 1
GCS_SYSID, GCS_COMPID = 255, 190        # the client: a ground station (MAV_COMP_ID_MISSIONPLANNER)

# the standard vocabulary used (common.xml)
CMD_INJECT_FAILURE = 420
CMD_REQUEST_MESSAGE = 512
CMD_SET_MESSAGE_INTERVAL = 511
CMD_DO_PAUSE_CONTINUE = 193
CMD_ENGINE_MALFUNCTION = 31050           # ours (dialects/propulsion.xml)
FAILURE_UNIT_SYSTEM_MOTOR = 101
FAILURE_TYPE_OK, FAILURE_TYPE_OFF, FAILURE_TYPE_STUCK = 0, 1, 2
MOTOR_FAILURES = {FAILURE_TYPE_OFF: "flameout", FAILURE_TYPE_STUCK: "n2-seizure"}
RESULT_NAMES = {0: "ACCEPTED", 1: "TEMPORARILY_REJECTED", 2: "DENIED", 3: "UNSUPPORTED",
                4: "FAILED", 5: "IN_PROGRESS"}
ACCEPTED, DENIED, UNSUPPORTED = 0, 2, 3
MSG_HEARTBEAT, MSG_AUTOPILOT_VERSION, MSG_EFI_STATUS = 0, 148, 225
MSG_MALFUNCTION_INFO, MSG_ENGINE_INDICATION = 44000, 44001

# ENGINE_MALFUNCTION_DENIED (dialects/propulsion.xml): the reason of a DENIED in result_param2
DENIED_ENGINE, DENIED_INDEX, DENIED_ACTION, DENIED_VALUE, DENIED_TIMING, DENIED_NOT_AVAILABLE, \
    DENIED_PARAM = range(1, 8)
ACTIONS = {0: "clear", 1: "insert", 2: "clear-all"}
KINDS = {"severity": 0, "sensor": 1, "loops": 2}

# link rates (wall clock) and limits
HEARTBEAT_S = 1.0
DEFAULT_INTERVAL_S = {MSG_ENGINE_INDICATION: 0.25, MSG_EFI_STATUS: 1.0}
MIN_INTERVAL_S = 0.01                   # 100 Hz per engine at most
PEER_ALIVE_S = 10.0                     # a peer not heard this long gets no streams
MAX_PEERS = 32                          # addresses followed at once (the oldest silent one goes)
PEER_QUEUE = 8192                       # datagrams queued per peer (beyond: dropped, counted)
PEER_QUEUE_BYTES = 1 << 20              # and bytes queued per peer
MAX_DATAGRAM = 4096                     # longer is not a MAVLink datagram (frames <= 280 bytes)
MAX_MESSAGES_PER_DATAGRAM = 4           # stations send one; a datagram packed with more is cut
MAX_ANSWERS_PER_FRAME = 64              # messages sent per frame in answer to requests
CATALOGUE_EVERY_S = 1.0                 # a station's whole catalogue at most this often
REASON_EVERY_S = 0.1                    # a refusal's reason in words at most this often a station
DRAIN_MAX = 4096                        # datagrams read from the socket per frame at most
BUDGET_MIN_S = 1.0e-3                   # reading and handling at most this per frame (an eighth
                                        # of a 120 Hz frame: a station's commands paced at 20
                                        # datagrams a frame are all handled however cheap the
                                        # frame itself is), ...
BUDGET_FRACTION = 0.3                   # ... or this fraction of the frame's own running cost
RECV_BUFFER_BYTES = 4 * 1024 * 1024     # the kernel's queue while the frame is busy
REPEAT_WINDOW_S = 5.0                   # a resent command (confirmation > 0) is answered again,
                                        # not done again, within this time
SIGNING_EPOCH_S = 1420070400            # MAVLink 2 signing timestamps: 10 us since 2015-01-01
STATUSTEXT_LEN = 50
SEVERITY_CRITICAL, SEVERITY_WARNING, SEVERITY_NOTICE, SEVERITY_INFO = 2, 4, 5, 6
ALERT_FIELDS = ("eng_fail", "oil_pressure_low", "oil_temperature", "oil_filter_bypass",
                "reverser_unlocked", "reverser_deployed", "starter_cutout", "egt_exceedance",
                "autostart_fault", "fire", "fire_loop_fault", "oil_chip")   # ENGINE_ALERT bits
CRITICAL_ALERTS = frozenset(("fire", "eng_fail"))
FUEL_DENSITY_LBM_PER_L = 1.76           # Jet A at 15 C, 0.80 kg/L (EFI_STATUS fuel in cm^3)


class LinkError(Exception):
    """A link that cannot be opened as asked (bad URL, refused address, bad key file)."""


# ------------------------------------------------------------------------------------ dialect
_DIALECT = None


def cache_dir() -> Path:
    """Where the generated dialect module is kept: $PLUGIN_CACHE_DIR, else $XDG_CACHE_HOME or
    ~/.cache, under propulsion-plugin/mavlink."""
    if os.environ.get("PLUGIN_CACHE_DIR"):
        return Path(os.environ["PLUGIN_CACHE_DIR"]) / "mavlink"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "propulsion-plugin" / "mavlink"


def _generate(xml: Path, out_py: Path) -> None:
    """pymavlink's own generator (MAVLink 2, Python 3, validated, strict units) on our XML, with
    the common.xml it includes taken from the pymavlink installed; written atomically."""
    import pymavlink
    from pymavlink.generator import mavgen
    shipped = Path(pymavlink.__file__).resolve().parent / "dialects" / "v20"
    with tempfile.TemporaryDirectory() as tmp:
        for f in ("common.xml", "standard.xml", "minimal.xml"):
            shutil.copy(shipped / f, tmp)
        src = Path(tmp) / "propulsion.xml"
        shutil.copy(xml, src)
        (Path(tmp) / "out").mkdir()
        log = io.StringIO()
        with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            ok = mavgen.mavgen(mavgen.Opts(str(Path(tmp) / "out" / "propulsion"),
                                           wire_protocol="2.0", language="Python3",
                                           validate=True, strict_units=True), [str(src)])
        made = Path(tmp) / "out" / "propulsion.py"
        if not ok or not made.is_file():
            raise LinkError(f"{xml}: pymavlink's generator failed:\n{log.getvalue()[-2000:]}")
        out_py.parent.mkdir(parents=True, exist_ok=True)
        part = out_py.with_suffix(f".{os.getpid()}.part")
        shutil.copy(made, part)
        os.replace(part, out_py)


def dialect(report=None):
    """The dialect module (generated at first use and cached; later runs import the cached one).
    report(text): told when it is being generated."""
    global _DIALECT
    if _DIALECT is not None:
        return _DIALECT
    ver = _pymavlink_version()
    key = hashlib.sha256(DIALECT_XML.read_bytes() + ver.encode())   # the XML and the generator
    name = f"propulsion_{key.hexdigest()[:16]}"
    path = cache_dir() / f"{name}.py"
    if not path.is_file():
        if report is not None:
            report(f"generating the MAVLink dialect {DIALECT_XML.name} with pymavlink {ver} "
                   f"(first use; cached in {path.parent})")
        try:
            _generate(DIALECT_XML, path)
        except OSError:                          # the cache is not writable: a temporary one
            path = Path(tempfile.mkdtemp(prefix="plugin-mavlink-")) / f"{name}.py"
            _generate(DIALECT_XML, path)
    spec = importlib.util.spec_from_file_location(f"plugin_mavlink_{name}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    _DIALECT = mod
    return mod


def _pymavlink_version() -> str:
    try:
        from importlib.metadata import version
        return version("pymavlink")
    except Exception:                            # noqa: BLE001  (an unusual install)
        return "unknown"


# ------------------------------------------------------------------------------------ addresses
def parse_url(url: str, listen: bool) -> tuple[str, int]:
    """udpin:HOST:PORT (listen) or udpout:HOST:PORT (connect) -> (host, port); LinkError."""
    kinds = ("udpin", "udp") if listen else ("udpout",)
    parts = url.split(":")
    if len(parts) == 2 and parts[0] not in ("udpin", "udp", "udpout", "tcp", "tcpin"):
        parts = [kinds[0]] + parts             # HOST:PORT alone
    if len(parts) != 3 or parts[0] not in kinds:
        raise LinkError(f"{url}: expected {kinds[0]}:HOST:PORT (e.g. "
                        f"{DEFAULT_URL if listen else DEFAULT_CONNECT})")
    try:
        port = int(parts[2])
    except ValueError:
        raise LinkError(f"{url}: port {parts[2]!r} is not a number") from None
    if not 0 <= port <= 65535 or (port == 0 and not listen):
        raise LinkError(f"{url}: port {port} is outside 1..65535")
    host = parts[1] or "127.0.0.1"
    try:
        socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_DGRAM)
    except socket.gaierror:
        raise LinkError(f"{url}: unknown host {host!r}") from None
    return host, port


def is_loopback(host: str) -> bool:
    try:
        addr = socket.getaddrinfo(host, None, socket.AF_INET, socket.SOCK_DGRAM)[0][4][0]
    except socket.gaierror:
        return False
    return ipaddress.ip_address(addr).is_loopback


def check_endpoint(url: str, key_file: str | None) -> None:
    """The URL and key of an endpoint, before anything is opened (LinkError says what is
    wrong): a non-loopback address needs a key."""
    host, _port = parse_url(url, listen=True)
    if key_file:
        load_key(key_file)
    elif not is_loopback(host):
        raise LinkError(f"listening on {host} (not loopback) needs signing: give "
                        "--instructor-key FILE (a passphrase; MAVProxy: signing setup)")


def load_key(path: str | Path) -> bytes:
    """The signing key from a file holding a passphrase: its SHA-256, as MAVProxy's `signing
    setup PASSPHRASE` derives it (the passphrase is the file's first line, one ASCII word)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise LinkError(f"{p}: cannot read the key file ({exc})") from None
    lines = text.splitlines()
    phrase = lines[0].strip() if lines else ""
    if not phrase:
        raise LinkError(f"{p}: the key file is empty (it holds a passphrase on its first line)")
    if len(phrase.split()) > 1 or not phrase.isascii():
        raise LinkError(f"{p}: the passphrase must be one word of ASCII characters (MAVProxy's "
                        "'signing setup PASSPHRASE' takes one word)")
    return hashlib.sha256(phrase.encode("ascii")).digest()


def signing_now() -> int:
    """The MAVLink 2 signing clock now: 10 us units since 2015-01-01."""
    return int((max(time.time(), SIGNING_EPOCH_S) - SIGNING_EPOCH_S) * 1e5)


def _setup_signing(sig, key: bytes, link_id: int, allow_unsigned) -> None:
    sig.secret_key = key
    sig.sign_outgoing = True
    sig.link_id = link_id
    sig.allow_unsigned_callback = allow_unsigned
    sig.timestamp = signing_now()


def _reset_parser(p) -> None:
    """A datagram is whole: bytes a truncated one left in the parser are dropped."""
    p.buf = bytearray()
    p.buf_index = 0
    p.expected_length = 8          # HEADER_LEN_V1 + 2, the parser's own start value


def _parse(parser, data: bytes, most: int) -> list:
    """At most `most` messages of one datagram (the parser decodes them one at a time: a datagram
    packed with frames costs no more than `most` of them)."""
    out = []
    m = parser.parse_char(data)
    while m is not None:
        out.append(m)
        if len(out) >= most:
            break
        m = parser.parse_char(b"")
    return out


def _framed(data: bytes) -> bool:
    """A datagram that starts with a whole MAVLink frame (v2 0xFD or v1 0xFE, its length byte
    within the datagram): the parser's work is spent only on these."""
    n = len(data)
    if n >= 12 and data[0] == 0xFD:
        return 12 + data[1] + (13 if data[2] & 1 else 0) <= n
    return n >= 8 and data[0] == 0xFE and 8 + data[1] <= n


def _finite(*xs: float) -> bool:
    return all(math.isfinite(x) for x in xs)


def _whole(x: float) -> bool:
    return math.isfinite(x) and x == int(x)


# ------------------------------------------------------------------------------------ endpoint
class Peer:
    """One address heard: its own parser (shared signing state), queue and counters."""

    def __init__(self, mod, addr, signing) -> None:
        self.addr = addr
        self.parser = mod.MAVLink(None, SYSID, COMPID)
        self.parser.robust_parsing = True
        self.parser.signing = signing
        self.queue: deque = deque()
        self.queued_bytes = 0
        self.heard_s = -math.inf              # last valid MAVLink message (wall clock)
        self.sysid = self.compid = None
        self.dropped = 0
        self.last_cmd = None                  # (key, result, param2, wall s) of the last command
        self.catalogue_s = -math.inf          # when its whole catalogue was last asked for
        self.reason_s = -math.inf             # when a refusal's reason was last said to it
        self.intervals = dict(DEFAULT_INTERVAL_S)        # its streams' rates (wall clock)
        self.due = {m: 0.0 for m in DEFAULT_INTERVAL_S}
        self.trusted = False                  # has sent a command we handled (signed, if on)

    def label(self) -> str:
        who = f" sys {self.sysid}/{self.compid}" if self.sysid is not None else ""
        return f"{self.addr[0]}:{self.addr[1]}{who}"


class Counters:
    def __init__(self) -> None:
        self.datagrams = 0
        self.messages = 0
        self.bad = 0               # not MAVLink (bad prefix, CRC, length, truncated)
        self.unsigned = 0          # signing on: unsigned (or unknown-key) packets ignored
        self.bad_signature = 0     # signing on: signed but wrong or replayed
        self.dropped = 0           # queue full (a flood)
        self.accepted = 0
        self.refused = 0
        self.not_for_us = 0        # addressed to another system or component
        self.unknown = 0           # valid frames of messages outside our dialect

    def text(self) -> str:
        return ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in vars(self).items())


class Endpoint:
    """The instructor station's endpoint of one flight (a udpin socket).

    url: udpin:HOST:PORT (port 0: an ephemeral port, see `.port`); key: the signing key (None:
    unsigned); a non-loopback address is refused unless key is given."""

    def __init__(self, url: str, catalogue: Catalogue, available: list, key: bytes | None = None,
                 report=None) -> None:
        host, port = parse_url(url, listen=True)
        if not is_loopback(host) and key is None:
            raise LinkError(f"{url}: listening on {host} (not loopback) needs signing: give "
                            "--instructor-key FILE (a passphrase; MAVProxy: signing setup)")
        self.mod = mod = dialect(report)
        self.cat = catalogue
        self.available = available       # per engine: the set of catalogue ids it has
        self.n = len(available)
        self.key = key
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECV_BUFFER_BYTES)
            sock.bind((host, port))
        except OSError as exc:
            sock.close()
            raise LinkError(f"{url}: cannot listen ({exc.strerror or exc})") from None
        sock.setblocking(False)
        self.sock = sock
        self.host, self.port = sock.getsockname()[:2]
        self.url = f"udpin:{self.host}:{self.port}"
        self.signing = mod.MAVLinkSigning()
        if key is not None:
            _setup_signing(self.signing, key, 0, self._allow_unsigned)
        self.out = mod.MAVLink(None, SYSID, COMPID)      # the packer of everything we send
        self.out.signing = self.signing
        self.peers: dict = {}
        self._rr: deque = deque()                        # peers with datagrams queued
        self.counters = Counters()
        self._hb_due = 0.0
        self.events: list[tuple[float, str]] = []        # this frame's (the flight takes them)
        self._last_active: list[dict] | None = None
        self._last_alerts: list[tuple] | None = None
        self._fuel_used_lbm = [0.0] * self.n
        self._budget_s = BUDGET_MIN_S
        self._later: deque = deque()       # (peer, key, flight -> messages) answered after a step
        self._later_keys: set = set()
        self._t_s = 0.0                    # the time of the frame whose values are sent
        self._text_id = 0                  # the last chunked STATUSTEXT's id
        self.ack_hook = None                             # test hook: (wall s) after each ACK
        self.closed = False

    # ------------------------------------------------------------- signing
    def _allow_unsigned(self, mav, msg_id: int) -> bool:
        """With signing on, only a HEARTBEAT may pass unsigned (or badly signed): it carries no
        command, and it makes the sender a peer that is shown the streams."""
        return msg_id == MSG_HEARTBEAT

    # ------------------------------------------------------------- receiving
    def _peer(self, addr, now: float):
        p = self.peers.get(addr)
        if p is not None:
            return p
        if len(self.peers) >= MAX_PEERS:
            # the table is full: the station heard least recently goes, first among those that
            # never sent a command we handled (listeners, junk), then among silent ones; a
            # newcomer waits if every one is a live commanding station
            untrusted = [q for q in self.peers.values() if not q.trusted]
            pool = untrusted or [q for q in self.peers.values()
                                 if now - q.heard_s >= PEER_ALIVE_S]
            if not pool:
                return None
            old = min(pool, key=lambda q: q.heard_s)
            del self.peers[old.addr]
            if old in self._rr:
                self._rr.remove(old)
        p = self.peers[addr] = Peer(self.mod, addr, self.signing)
        return p

    def _drain(self, now: float, deadline: float) -> None:
        """Datagrams from the socket into their peers' queues, until the socket is empty or the
        deadline (a blast beyond that waits in the kernel's buffer, or is dropped there)."""
        sock, c = self.sock, self.counters
        for k in range(DRAIN_MAX):
            if k & 7 == 7 and time.perf_counter() >= deadline:
                return
            try:
                data, addr = sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:                       # e.g. ICMP port unreachable from a peer gone
                continue
            c.datagrams += 1
            p = self._peer(addr, now)
            if p is None:
                c.dropped += 1
                continue
            if len(data) > MAX_DATAGRAM:
                c.bad += 1
                continue
            if len(p.queue) >= PEER_QUEUE or p.queued_bytes + len(data) > PEER_QUEUE_BYTES:
                p.dropped += 1
                c.dropped += 1
                continue
            if not p.queue:
                self._rr.append(p)
            p.queue.append(data)
            p.queued_bytes += len(data)

    def receive(self, flight) -> None:
        """Drain the socket, then handle what is queued within this frame's time budget."""
        t0 = time.perf_counter()
        now = time.monotonic()
        if self.key is not None:
            self.signing.timestamp = max(self.signing.timestamp, signing_now())
        deadline = t0 + self._budget_s                   # reading and handling together:
        self._drain(now, t0 + 0.5 * self._budget_s)      # reading at most half of it
        self._handle_queued(flight, now, deadline)
        if now >= self._hb_due:                  # the link lives on while frozen too
            self._hb_due = max(self._hb_due + HEARTBEAT_S, now)
            self._broadcast(self._heartbeat(flight), now)

    def serve_until(self, flight, deadline: float) -> None:
        """The time a real-time frame would sleep, spent on the link instead: wait for
        datagrams, read and handle them as they come (fair across senders) until the deadline
        (time.perf_counter()). ACKs go out at once; effects start in the next engine step."""
        rr = self._rr
        while True:
            left = deadline - time.perf_counter()
            if left <= 0.0:
                return
            if not rr:
                try:
                    ready, _, _ = select.select([self.sock], [], [], left)
                except (OSError, ValueError):
                    time.sleep(max(0.0, deadline - time.perf_counter()))
                    return
                if not ready:
                    return
            now = time.monotonic()
            self._drain(now, deadline)
            self._handle_queued(flight, now, deadline)

    def _handle_queued(self, flight, now: float, deadline: float) -> None:
        """Queued datagrams, one per sender in turn, until the queues are empty or the deadline
        (time.perf_counter()) has passed (checked after each: at least one is handled)."""
        rr = self._rr
        while rr:
            p = rr.popleft()
            data = p.queue.popleft()
            p.queued_bytes -= len(data)
            if p.queue:
                rr.append(p)
            self._datagram(flight, p, data, now)
            if time.perf_counter() >= deadline:
                return

    def _datagram(self, flight, p: Peer, data: bytes, now: float) -> None:
        c = self.counters
        if not _framed(data):                    # not MAVLink at all: no parsing spent on it
            c.bad += 1
            return
        _reset_parser(p.parser)
        sig = self.signing
        before = (sig.badsig_count, sig.reject_count)
        stamps = dict(sig.stream_timestamps) if self.key is not None else None
        try:
            msgs = _parse(p.parser, data, MAX_MESSAGES_PER_DATAGRAM)
        except Exception:                        # noqa: BLE001  (the codec must not stop us)
            c.bad += 1
            return
        if p.parser.buf_len() > 0 and len(msgs) >= MAX_MESSAGES_PER_DATAGRAM:
            c.dropped += 1                       # the rest of a datagram packed with frames
        if stamps is not None and sig.badsig_count > before[0]:
            # pymavlink records a stream's timestamp before it checks the signature: a forged
            # packet with a future timestamp would then lock the real station out
            for m in msgs:                       # a good one in the same datagram stands
                if getattr(m, "_signed", False):
                    h, buf = m.get_header(), m.get_msgbuf()
                    stamps[(buf[-13], h.srcSystem, h.srcComponent)] = \
                        int.from_bytes(bytes(buf[-12:-6]), "little")
            sig.stream_timestamps.clear()
            sig.stream_timestamps.update(stamps)
        for m in msgs:
            kind = m.get_type()
            if kind == "BAD_DATA":
                if "signature" in str(getattr(m, "reason", "")):
                    if sig.badsig_count > before[0]:
                        c.bad_signature += 1
                    else:
                        c.unsigned += 1
                    before = (sig.badsig_count, sig.reject_count)
                else:
                    c.bad += 1
                continue
            if kind.startswith("UNKNOWN"):
                c.unknown += 1                   # a valid frame of a message we do not know
                continue
            c.messages += 1
            hdr = m.get_header()
            p.heard_s = now
            p.sysid, p.compid = hdr.srcSystem, hdr.srcComponent
            if kind == "COMMAND_LONG":
                self._command(flight, p, m, (m.param1, m.param2, m.param3, m.param4, m.param5,
                                             m.param6, m.param7), m.confirmation, now)
            elif kind == "COMMAND_INT":
                self._command(flight, p, m, (m.param1, m.param2, m.param3, m.param4,
                                             float(m.x), float(m.y), m.z), 0, now)

    # ------------------------------------------------------------- commands
    def _command(self, flight, p: Peer, m, params: tuple, confirmation: int, now: float) -> None:
        c = self.counters
        if m.target_system not in (0, SYSID) or m.target_component not in (0, COMPID):
            c.not_for_us += 1
            return
        p.trusted = True                          # past the signature check, if signing is on
        cmd = m.command
        key = (cmd, params)
        last = p.last_cmd
        if confirmation > 0 and last is not None and last[0] == key \
                and now - last[3] <= REPEAT_WINDOW_S:
            self._ack(p, cmd, last[1], last[2])   # a resend of what was done: answered again
            return
        try:
            result, param2, text = self._dispatch(flight, p, cmd, params)
        except Exception as exc:                  # noqa: BLE001  (a flight never stops on one)
            result, param2, text = 4, 0, f"failed: {type(exc).__name__}: {exc}"
        p.last_cmd = (key, result, param2, now)
        name = self._command_name(cmd)
        verdict = RESULT_NAMES.get(result, str(result))
        if result == ACCEPTED:
            c.accepted += 1
        else:
            c.refused += 1
            if result == DENIED and text and now - p.reason_s >= REASON_EVERY_S:
                p.reason_s = now                  # the reason in words, not for every one of a
                for m in self._statustext(SEVERITY_WARNING, f"DENIED: {text}"):   # flood
                    self._send_to(p, m, now)
        self._ack(p, cmd, result, param2)
        args = ", ".join(f"{x:g}" for x in params)
        self.events.append((flight.t_s, f"instructor {p.label()}: {name} ({args}): {verdict}"
                                        + (f" ({text})" if text else "")))

    def _command_name(self, cmd: int) -> str:
        e = self.mod.enums["MAV_CMD"].get(cmd)
        return e.name if e is not None else f"command {cmd}"

    def _ack(self, p: Peer, cmd: int, result: int, param2: int) -> None:
        msg = self.mod.MAVLink_command_ack_message(cmd, result, 0, int(param2),
                                                   p.sysid or 0, p.compid or 0)
        self._send_to(p, msg, 0.0)
        if self.ack_hook is not None:
            self.ack_hook(time.perf_counter())

    def _dispatch(self, flight, p: Peer, cmd: int, params: tuple) -> tuple[int, int, str]:
        """(MAV_RESULT, result_param2, words) of one command; carried out when ACCEPTED."""
        if cmd == CMD_ENGINE_MALFUNCTION:
            return self._malfunction(flight, p, params)
        if cmd == CMD_INJECT_FAILURE:
            return self._inject_failure(flight, p, params)
        if cmd == CMD_REQUEST_MESSAGE:
            return self._request_message(flight, p, params)
        if cmd == CMD_SET_MESSAGE_INTERVAL:
            return self._set_interval(p, params)
        if cmd == CMD_DO_PAUSE_CONTINUE:
            v = params[0]
            if not _whole(v) or v not in (0.0, 1.0):
                return DENIED, DENIED_PARAM, f"param1 {v:g}: 0 pause or 1 continue"
            flight.set_frozen(v == 0.0, f"instructor {p.label()}")
            return ACCEPTED, 0, ""
        return UNSUPPORTED, 0, ""

    def _engines(self, x: float) -> tuple[int, str]:
        """A link engine number (1..n, 0: all) -> (bus engine, -1 all) or a DENIED reason."""
        if not _whole(x) or not 0 <= x <= self.n:
            return -2, (f"engine {x:g}: this aircraft has engines 1..{self.n} (0: all)"
                        if math.isfinite(x) else f"engine {x}: not a number")
        return int(x) - 1, ""

    def _submit(self, flight, cmd: Command) -> tuple[int, int, str]:
        try:
            flight.prop.submit(cmd)
        except ValueError as exc:
            text = str(exc)
            code = DENIED_NOT_AVAILABLE if "not available" in text else DENIED_VALUE
            return DENIED, code, text
        return ACCEPTED, 0, ""

    def _malfunction(self, flight, p: Peer, params: tuple) -> tuple[int, int, str]:
        p1, p2, p3, p4, p5, p6, _ = params
        eng, why = self._engines(p1)
        if eng == -2:
            return DENIED, DENIED_ENGINE, why
        if not _whole(p3) or int(p3) not in ACTIONS:
            return DENIED, DENIED_ACTION, f"action {p3:g}: 1 insert, 0 clear, 2 clear all"
        action = ACTIONS[int(p3)]
        src = f"instructor {p.label()}"
        if action == "clear-all":
            return self._submit(flight, Command("clear-all", eng, "", 0.0, 0.0, 0.0, src))
        if not _whole(p2) or not 0 <= p2 < len(self.cat.entries):
            return DENIED, DENIED_INDEX, (f"index {p2:g}: the catalogue has entries 0.."
                                          f"{len(self.cat.entries) - 1}")
        e = self.cat.entries[int(p2)]
        for i in (range(self.n) if eng == -1 else (eng,)):
            if e.id not in self.available[i]:
                return DENIED, DENIED_NOT_AVAILABLE, f"{e.id} is not available on engine {i + 1}"
        if action == "clear":
            return self._submit(flight, Command("clear", eng, e.id, 0.0, 0.0, 0.0, src))
        if not _finite(p5, p6) or not (0.0 <= p5 <= 86400.0 and 0.0 <= p6 <= 86400.0):
            return DENIED, DENIED_TIMING, f"onset {p5:g} s, ramp {p6:g} s: each 0..86400 s"
        if not math.isfinite(p4):
            return DENIED, DENIED_VALUE, f"{e.id}: value {p4} is not a number"
        return self._submit(flight, Command("insert", eng, e.id, float(p4), float(p5),
                                            float(p6), src))

    def _inject_failure(self, flight, p: Peer, params: tuple) -> tuple[int, int, str]:
        unit, ftype, inst = params[0], params[1], params[2]
        if not _finite(unit, ftype, inst):
            return DENIED, DENIED_PARAM, "a parameter is not a number"
        if unit != FAILURE_UNIT_SYSTEM_MOTOR or ftype not in (FAILURE_TYPE_OK, FAILURE_TYPE_OFF,
                                                              FAILURE_TYPE_STUCK):
            return UNSUPPORTED, 0, ""
        eng, why = self._engines(inst)
        if eng == -2:
            return DENIED, DENIED_ENGINE, why
        src = f"instructor {p.label()}"
        if ftype == FAILURE_TYPE_OK:
            return self._submit(flight, Command("clear-all", eng, "", 0.0, 0.0, 0.0, src))
        mid = MOTOR_FAILURES[int(ftype)]
        for i in (range(self.n) if eng == -1 else (eng,)):
            if mid not in self.available[i]:
                return DENIED, DENIED_NOT_AVAILABLE, f"{mid} is not available on engine {i + 1}"
        return self._submit(flight, Command("insert", eng, mid, 1.0, 0.0, 0.0, src))

    def _request_message(self, flight, p: Peer, params: tuple) -> tuple[int, int, str]:
        mid, p2 = params[0], params[1]
        if not _whole(mid):
            return DENIED, DENIED_PARAM, f"message id {mid}: not a whole number"
        mid = int(mid)
        if mid == MSG_MALFUNCTION_INFO:
            n = len(self.cat.entries)
            if not _whole(p2) or not (p2 == -1 or 0 <= p2 < n):
                return DENIED, DENIED_INDEX, f"index {p2:g}: 0..{n - 1}, or -1 for every entry"
            idx = range(n) if p2 == -1 else (int(p2),)
            if p2 == -1:
                now = time.monotonic()
                if now - p.catalogue_s < CATALOGUE_EVERY_S:
                    return 1, 0, ""              # TEMPORARILY_REJECTED: it is on its way
                p.catalogue_s = now
            self._answer(p, (mid, p2), lambda f: [self._info(k) for k in idx])
            return ACCEPTED, 0, ""
        if mid in (MSG_ENGINE_INDICATION, MSG_EFI_STATUS):
            eng, why = self._engines(p2)
            if eng == -2:
                return DENIED, DENIED_ENGINE, why
            make = self._indication if mid == MSG_ENGINE_INDICATION else self._efi
            which = range(self.n) if eng == -1 else (eng,)
            self._answer(p, (mid, p2), lambda f: [make(f, i) for i in which])
            return ACCEPTED, 0, ""
        if mid == MSG_HEARTBEAT:
            self._answer(p, (mid,), lambda f: [self._heartbeat(f)])
            return ACCEPTED, 0, ""
        if mid == MSG_AUTOPILOT_VERSION:
            self._answer(p, (mid,), lambda f: [self._version()])
            return ACCEPTED, 0, ""
        return UNSUPPORTED, 0, ""

    def _answer(self, p: Peer, key: tuple, make) -> None:
        """A request's answer, made from the next frame's values; the same request from the
        same station already waiting is answered once."""
        k = (p.addr, key)
        if k not in self._later_keys:
            self._later_keys.add(k)
            self._later.append((p, k, make))

    def _set_interval(self, p: Peer, params: tuple) -> tuple[int, int, str]:
        """A stream's rate for the station that asks (each station has its own)."""
        mid, us = params[0], params[1]
        if not _whole(mid) or int(mid) not in DEFAULT_INTERVAL_S:
            return UNSUPPORTED, 0, ""
        mid = int(mid)
        if not math.isfinite(us):
            return DENIED, DENIED_PARAM, f"interval {us}: not a number"
        if us == -1:
            p.intervals[mid] = math.inf
        elif us == 0:
            p.intervals[mid] = DEFAULT_INTERVAL_S[mid]
        elif us >= MIN_INTERVAL_S * 1e6:
            p.intervals[mid] = us * 1e-6
        else:
            return DENIED, DENIED_PARAM, (f"interval {us:g} us: -1 off, 0 default, or "
                                          f"{MIN_INTERVAL_S * 1e6:.0f} us or more")
        p.due[mid] = time.monotonic()
        return ACCEPTED, 0, ""

    # ------------------------------------------------------------- sending
    def _statustext(self, severity: int, text: str) -> list:
        """STATUSTEXT messages of a text: one if it fits in 50 characters, else chunks with a
        common id (MAVLink 2's chunk_seq) that a station joins."""
        raw = text.encode("ascii", "replace")
        if len(raw) <= STATUSTEXT_LEN:
            return [self.mod.MAVLink_statustext_message(severity, raw)]
        self._text_id = self._text_id % 65535 + 1
        starts = list(range(0, len(raw), STATUSTEXT_LEN))
        if len(raw) % STATUSTEXT_LEN == 0:
            starts.append(len(raw))              # an empty last chunk ends the text
        return [self.mod.MAVLink_statustext_message(severity, raw[k:k + STATUSTEXT_LEN],
                                                    self._text_id, n)
                for n, k in enumerate(starts)]

    def _send_to(self, p: Peer, msg, now: float) -> None:
        try:
            self.sock.sendto(msg.pack(self.out), p.addr)
        except OSError:
            pass                                     # a peer gone: UDP says nothing
        self.out.seq = (self.out.seq + 1) % 256

    def _alive(self, now: float) -> list:
        return [p for p in self.peers.values() if now - p.heard_s <= PEER_ALIVE_S]

    def _broadcast(self, msg, now: float) -> None:
        peers = self._alive(now)
        if not peers:
            return
        buf = msg.pack(self.out)
        self.out.seq = (self.out.seq + 1) % 256
        for p in peers:
            try:
                self.sock.sendto(buf, p.addr)
            except OSError:
                pass

    def _heartbeat(self, flight):
        mod = self.mod
        frozen = getattr(flight, "frozen", False)
        return mod.MAVLink_heartbeat_message(
            mod.MAV_TYPE_FIXED_WING, mod.MAV_AUTOPILOT_GENERIC, 0, 0,
            mod.MAV_STATE_STANDBY if frozen else mod.MAV_STATE_ACTIVE, 3)

    def _version(self):
        mod = self.mod
        caps = mod.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | mod.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
        return mod.MAVLink_autopilot_version_message(caps, 0, 0, 0, 0, [0] * 8, [0] * 8,
                                                     [0] * 8, 0, 0, 0)

    def _info(self, k: int):
        e = self.cat.entries[k]
        mask = sum(1 << i for i in range(self.n) if e.id in self.available[i])
        return self.mod.MAVLink_engine_malfunction_info_message(
            k, len(self.cat.entries), KINDS[e.kind], mask, e.id.encode()[:32],
            e.system.encode()[:16])

    def _indication(self, flight, i: int):
        prop = flight.prop
        s, o = prop.systems[i], prop.outs[i]
        ind, a = s.indicated, s.alerts
        alerts = sum(1 << k for k, x in enumerate(a) if x)
        return self.mod.MAVLink_engine_indication_message(
            _ms(self._t_s), prop.bus.masks[i], ind.n1_pct, ind.n2_pct, _c(ind.egt_degR),
            _c(ind.egt_max_degR), ind.fuel_flow_pph, ind.oil_pressure_psid,
            _c(ind.oil_temperature_degR), ind.oil_quantity_qt, ind.vibration_n1,
            ind.vibration_n2, alerts, i + 1, o.phase_code, prop.codes()[i],
            ind.invalid_mask & 0xFF)

    def _efi(self, flight, i: int):
        """EFI_STATUS for stations on the standard dialect: rpm the core's (N2 x its 100 %
        speed), fuel flow and fuel used in cm^3 (Jet A at 0.80 kg/L), EGT, engine load = N1 %,
        throttle position = the lever in %."""
        prop = flight.prop
        ind = prop.systems[i].indicated
        rpm = ind.n2_pct / 100.0 * prop.core_rpm_100[i]
        flow_cm3_min = ind.fuel_flow_pph / FUEL_DENSITY_LBM_PER_L / 60.0 * 1000.0
        used_cm3 = self._fuel_used_lbm[i] / FUEL_DENSITY_LBM_PER_L * 1000.0
        health = 0 if (s := prop.systems[i].alerts).eng_fail or s.fire else 1
        lever = flight.controls[i].throttle_norm * 100.0
        return self.mod.MAVLink_efi_status_message(
            health, float(i + 1), rpm, used_cm3, flow_cm3_min, ind.n1_pct, lever, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, _c(ind.egt_degR), 0.0, 0.0, 0.0, 0.0)

    def send(self, flight, t_s: float, advance: bool = True) -> None:
        """After the frame's engine step: answers to requests, streams, STATUSTEXTs, all of
        the frame at t_s (advance False: a frozen frame, time stands)."""
        now = time.monotonic()
        self._t_s = t_s
        sent = 0
        later = self._later
        while later and sent < MAX_ANSWERS_PER_FRAME:    # this frame's values, after its step
            p, k, make = later.popleft()
            self._later_keys.discard(k)
            for m in make(flight):
                self._send_to(p, m, now)
                sent += 1
        prop = flight.prop
        if advance:
            for i, o in enumerate(prop.outs):
                self._fuel_used_lbm[i] += o.fuel_flow_pph / 3600.0 * flight.dt_s
            self._statustexts(flight, now)
        if not self.peers:
            return
        alive = self._alive(now)
        for mid, make in ((MSG_ENGINE_INDICATION, self._indication), (MSG_EFI_STATUS, self._efi)):
            due = [p for p in alive if now >= p.due[mid]]
            if not due:
                continue
            for p in due:
                iv = p.intervals[mid]
                p.due[mid] = max(p.due[mid] + iv, now) if iv != math.inf else math.inf
            bufs = []
            for i in range(self.n):               # packed once, sent to each station due
                bufs.append(make(flight, i).pack(self.out))
                self.out.seq = (self.out.seq + 1) % 256
            for p in due:
                for buf in bufs:
                    try:
                        self.sock.sendto(buf, p.addr)
                    except OSError:
                        pass

    def _statustexts(self, flight, now: float) -> None:
        prop = flight.prop
        bus = prop.bus
        if self._last_active is None or bus.changed:
            act = [{m: a.value for m, a in e.items()} for e in bus.active]
            if self._last_active is not None:
                for i, (was, isn) in enumerate(zip(self._last_active, act)):
                    for mid in sorted(isn):
                        if was.get(mid) != isn[mid]:
                            self._broadcast(self.mod.MAVLink_statustext_message(
                                SEVERITY_NOTICE,
                                _text(f"ENG{i + 1} {mid} INSERTED {isn[mid]:g}")), now)
                    for mid in sorted(set(was) - set(isn)):
                        self._broadcast(self.mod.MAVLink_statustext_message(
                            SEVERITY_INFO, _text(f"ENG{i + 1} {mid} CLEARED")), now)
            self._last_active = act
        alerts = [s.alerts for s in prop.systems]
        if self._last_alerts is not None and alerts != self._last_alerts:
            from .systems.indications import alert_text
            for i, (was, isn) in enumerate(zip(self._last_alerts, alerts)):
                for name, w, x in zip(ALERT_FIELDS, was, isn):
                    if x and not w:
                        sev = SEVERITY_CRITICAL if name in CRITICAL_ALERTS else SEVERITY_WARNING
                        text = alert_text(name)
                        text = f"ENG{i + 1} FIRE" if name == "fire" else f"ENG{i + 1} {text}"
                        self._broadcast(self.mod.MAVLink_statustext_message(sev, _text(text)),
                                        now)
        self._last_alerts = alerts

    def frame_cost(self, plugin_s: float) -> None:
        """The frame's own median cost (without the link) sets the handling budget."""
        self._budget_s = max(BUDGET_MIN_S, BUDGET_FRACTION * plugin_s)

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self.sock.close()


def _text(s: str) -> bytes:
    return s.encode("ascii", "replace")[:STATUSTEXT_LEN]


def _c(t_degR: float) -> float:
    return t_degR / 1.8 - 273.15


def _ms(t_s: float) -> int:
    return max(0, min(0xFFFFFFFF, int(round(t_s * 1000.0))))


def open_endpoint(url: str, prop, key_file: str | None = None, report=None) -> Endpoint:
    """The endpoint for a flight's propulsion (its bus's catalogue and engines)."""
    key = load_key(key_file) if key_file else None
    bus = prop.bus
    available = [set(bus.mags[i]) for i in range(bus.n)]
    return Endpoint(url, bus.cat, available, key, report)


# ------------------------------------------------------------------------------------ client
class Ack(NamedTuple):
    result: int
    param2: int
    round_trip_s: float
    text: str                  # a STATUSTEXT the endpoint sent with a refusal ("" if none)

    @property
    def name(self) -> str:
        return RESULT_NAMES.get(self.result, str(self.result))


class Client:
    """An instructor station: a udpout link to the endpoint (our dialect, optionally signed).

    Its link id for signing is random (two stations with the same key and ids keep separate
    timestamp streams)."""

    def __init__(self, url: str = DEFAULT_CONNECT, key: bytes | None = None,
                 sysid: int = GCS_SYSID, compid: int = GCS_COMPID) -> None:
        host, port = parse_url(url, listen=False)
        self.mod = mod = dialect()
        self.dest = (socket.gethostbyname(host), port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1" if is_loopback(host) else "", 0))
        self.sock.setblocking(False)
        self.mav = mod.MAVLink(None, sysid, compid)
        self.mav.robust_parsing = True
        if key is not None:
            _setup_signing(self.mav.signing, key, random.randint(1, 255), None)
        self.inbox: deque = deque()
        self.statustexts: list[str] = []
        self._chunks: dict = {}

    def close(self) -> None:
        self.sock.close()

    def send(self, msg) -> None:
        if self.mav.signing.secret_key is not None:
            self.mav.signing.timestamp = max(self.mav.signing.timestamp, signing_now())
        buf = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        self.sock.sendto(buf, self.dest)

    def heartbeat(self) -> None:
        mod = self.mod
        self.send(mod.MAVLink_heartbeat_message(mod.MAV_TYPE_GCS, mod.MAV_AUTOPILOT_INVALID, 0, 0,
                                                mod.MAV_STATE_ACTIVE, 3))

    def poll(self, timeout_s: float = 0.0) -> list:
        """The messages that have arrived, waiting up to timeout_s for the first of them."""
        r, _, _ = select.select([self.sock], [], [], max(0.0, timeout_s))
        out = []
        if not r:
            return out
        while True:
            try:
                data, _addr = self.sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return out
            except OSError:
                continue
            _reset_parser(self.mav)
            for m in self.mav.parse_buffer(data) or ():
                if m.get_type() == "STATUSTEXT":
                    self._statustext(m)
                if m.get_type() != "BAD_DATA":
                    out.append(m)

    def _statustext(self, m) -> None:
        """A STATUSTEXT said whole: chunks (id != 0) joined until one shorter than 50."""
        if not m.id:
            self.statustexts.append(m.text)
            return
        parts = self._chunks.setdefault(m.id, {})
        parts[m.chunk_seq] = m.text
        if len(m.text) < STATUSTEXT_LEN:
            self.statustexts.append("".join(parts[k] for k in sorted(parts)))
            del self._chunks[m.id]

    def command(self, command: int, params, timeout_s: float = 3.0,
                resend_s: float = 0.25) -> Ack | None:
        """COMMAND_LONG to the vehicle (1/1), resent with confirmation + 1 every resend_s until
        its COMMAND_ACK; None when none came within timeout_s. Other messages received meanwhile
        go to `inbox`."""
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        t0 = time.perf_counter()
        end = time.monotonic() + timeout_s
        conf = 0
        n_text = len(self.statustexts)
        ack = None
        while time.monotonic() < end and ack is None:
            self.send(self.mod.MAVLink_command_long_message(SYSID, COMPID, command, conf, *p))
            conf = min(conf + 1, 255)
            until = min(end, time.monotonic() + resend_s)
            while ack is None and time.monotonic() < until:
                for m in self.poll(until - time.monotonic()):
                    if ack is None and m.get_type() == "COMMAND_ACK" and m.command == command \
                            and m.target_system in (0, self.mav.srcSystem) \
                            and m.target_component in (0, self.mav.srcComponent):
                        texts = [x for x in self.statustexts[n_text:]
                                 if x.startswith("DENIED")] if m.result != ACCEPTED else []
                        ack = Ack(m.result, m.result_param2, time.perf_counter() - t0,
                                  texts[-1] if texts else "")
                    else:
                        self.inbox.append(m)
        return ack

    def catalogue(self, timeout_s: float = 3.0) -> list | None:
        """Every ENGINE_MALFUNCTION_INFO (by index), fetched over the link; None: no answer."""
        for _attempt in range(3):
            ack = self.command(CMD_REQUEST_MESSAGE, (MSG_MALFUNCTION_INFO, -1), timeout_s / 3)
            if ack is None:
                continue
            if ack.result == 1:                  # TEMPORARILY_REJECTED: asked too often
                time.sleep(CATALOGUE_EVERY_S)
                continue
            if ack.result != ACCEPTED:
                return None
            got: dict = {}
            count = None
            end = time.monotonic() + timeout_s / 3
            while time.monotonic() < end and (count is None or len(got) < count):
                msgs = list(self.inbox) + self.poll(0.05)
                self.inbox.clear()
                for m in msgs:
                    if m.get_type() == "ENGINE_MALFUNCTION_INFO":
                        got[m.index] = m
                        count = m.count
                    else:
                        self.inbox.append(m)
            if count is not None and len(got) == count:
                return [got[k] for k in range(count)]
        return None


def describe_mask(mask: int, names) -> list[str]:
    return [n for k, n in enumerate(names) if mask >> k & 1]


def sensor_mode_names() -> dict:
    return dict(SENSOR_MODES)


def version_text() -> str:
    return f"pymavlink {_pymavlink_version()}, Python {sys.version.split()[0]}"
