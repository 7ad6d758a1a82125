"""The Directed Perception PTU-46 ASCII command set, and the host link that speaks it.

Commands are tokens ended by a space: `PP1200` (pan to position 1200), `PP` (query the pan
position), `PS`/`TS` speeds, `PR`/`TR` resolution, `PN`/`PX`/`TN`/`TX` limits, `H` halt,
`ED` echo off, `FT` terse feedback. In terse mode each token gets one reply line: `*` and an
optional value on success, `!` and a reason on error. Positions count in resolution steps.
"""

from __future__ import annotations

import re
import threading
import time
from collections import deque
from dataclasses import dataclass

from ..errors import CommunicationError
from .endpoint import FrameCounters
from .link import DeviceLink
from .transport import Transport

TOKEN = re.compile(r"^([A-Z]{1,2})(-?\d+)?$")
SET_KINDS = ("PP=", "TP=", "PS=", "TS=", "H")
POLL = "PP TP"  # position queries: the keep-alive and the telemetry at once
SETUP = "ED FT"  # echo off, terse feedback


def kind_of(token: str) -> str:
    """`PP` for a query, `PP=` for a set command, the letters otherwise."""
    match = TOKEN.match(token.upper())
    if match is None:
        return token
    letters, value = match.groups()
    return f"{letters}=" if value is not None and letters in ("PP", "TP", "PS", "TS") else letters


def is_query(token: str) -> bool:
    """Queries (`PP`, `PR`, ...) are answered with a value; set commands and `H` with `*` alone."""
    match = TOKEN.match(token.upper())
    no_value = ("H", "ED", "EE", "FT", "FV")
    return match is not None and match.group(2) is None and match.group(1) not in no_value


@dataclass(frozen=True)
class PtuReply:
    command: str
    ok: bool
    text: str  # the value or the reason, without the leading * or !
    received: float

    @property
    def value(self) -> float:
        return float(self.text.split()[0])


class Ptu46Codec:
    """Host side: sends tokens, pairs each reply line with the oldest unanswered token."""

    def __init__(self, transport: Transport, pending_limit: int = 64) -> None:
        self.transport = transport
        self.counters = FrameCounters()
        self._pending: deque[str] = deque(maxlen=pending_limit)
        self._buffer = bytearray()
        self._lock = threading.Lock()

    def send(self, commands: str) -> None:
        """Tokens are queued before they are written, under a lock, so that replies pair in order
        even when the link worker and a caller send at once."""
        tokens = commands.split()
        with self._lock:
            self._pending.extend(tokens)
            self.transport.write(("".join(f"{t} " for t in tokens)).encode("ascii"))
            self.counters.sent += len(tokens)

    def forget(self) -> None:
        """Drop unanswered tokens and buffered bytes (after the echo and feedback modes change)."""
        with self._lock:
            self._pending.clear()
            self._buffer.clear()

    def receive(self, timeout: float) -> list[PtuReply]:
        data = self.transport.read(timeout)
        if not data:
            return []
        self._buffer.extend(data)
        replies = []
        while (end := self._buffer.find(b"\n")) >= 0:
            line = self._buffer[:end].decode("ascii", "replace")
            del self._buffer[:end + 1]
            start = min((i for i in (line.find("*"), line.find("!")) if i >= 0), default=-1)
            line = line[start:].strip() if start >= 0 else line.strip()  # drop echoed input
            if not line or start < 0 or not self._pending:
                if line:
                    self.counters.bad_frames += 1
                continue
            reply = PtuReply(self._pending.popleft(), line[0] == "*", line[1:].strip(), time.monotonic())
            if reply.ok and is_query(reply.command) != bool(reply.text):
                # Out of step (a reply was lost): drop what is queued; the next poll realigns.
                self.counters.bad_frames += 1
                self._pending.clear()
                continue
            self.counters.received += 1
            replies.append(reply)
        return replies


class Ptu46Link(DeviceLink):
    """Echo off and terse feedback on every (re)opened port; position queries as keep-alive."""

    alive_kind = "PP"
    reply_kinds = SET_KINDS

    def __init__(self, device: str, config, on_lost=None) -> None:
        super().__init__(device, config, "TP", on_lost=on_lost)

    def _make_codec(self, transport: Transport) -> Ptu46Codec:
        return Ptu46Codec(transport, self.config.queue_size)

    def _keepalive(self) -> str:
        if not self.healthy:
            self._codec.forget()  # while the unit is silent, only the newest poll can be answered
        return POLL

    def _classify(self, message: PtuReply) -> str:
        return kind_of(message.command)

    def _on_open(self) -> None:
        self._codec.forget()
        self._codec.send(SETUP)
        deadline, answered = time.monotonic() + self.config.reply_timeout, 0
        while answered < len(SETUP.split()):
            if time.monotonic() > deadline:
                raise OSError(f"no reply to {SETUP!r} within {self.config.reply_timeout:.2f} s")
            answered += len(self._codec.receive(self.config.poll_period))

    def query(self, token: str) -> PtuReply:
        """Send a query and wait for its reply; CommunicationError when the unit refuses it."""
        self.require_healthy()
        sent = time.monotonic()
        self.send(token)
        kind = kind_of(token)
        self.wait_for(lambda: self.received_after(kind, sent) is not None, self.config.reply_timeout,
                      f"reply to {token}")
        return self._check(self.received_after(kind, sent))

    def command(self, *tokens: str) -> None:
        """Send set commands together and wait for every reply; raise on the first refusal."""
        self.require_healthy()
        with self._changed:
            self._replies.clear()
        self.send(" ".join(tokens))
        self.wait_for(lambda: {r.command for r in self._replies} >= set(tokens), self.config.reply_timeout,
                      f"replies to {' '.join(tokens)}")
        for reply in list(self._replies):
            self._check(reply)

    def _check(self, reply: PtuReply) -> PtuReply:
        if not reply.ok:
            raise CommunicationError(self.device, f"{self.config.port} refused {reply.command}: {reply.text}")
        return reply


class Ptu46DeviceCodec:
    """Device side: whitespace-separated tokens in, reply lines (CR LF) out."""

    def __init__(self, transport: Transport) -> None:
        self.transport = transport
        self.counters = FrameCounters()
        self._partial = ""

    def send(self, line: str) -> None:
        self.transport.write(line.encode("ascii"))
        self.counters.sent += 1

    def receive(self, timeout: float) -> list[str]:
        data = self.transport.read(timeout)
        if not data:
            return []
        text = self._partial + data.decode("ascii", "replace")
        tokens = text.split()
        self._partial = "" if text[-1:].isspace() else tokens.pop() if tokens else ""
        self.counters.received += len(tokens)
        return tokens
