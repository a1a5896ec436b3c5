"""The complete records of an MCAP file or a ROS 1 bag that ends early: a recording cut off
(power lost, recorder killed) before its summary and footer (MCAP) or its index (ROS 1: a
``.bag.active`` file, or one cut short) were written, which ``rosbags`` (like most readers)
refuses.  The file is scanned from the start, record by record (MCAP: opcode u8,
length u64, body), into chunks (decompressed with ``rosbags``' own decompressors), keeping
schemas, channels and messages up to the first incomplete record.  ``check`` then judges the
messages it holds, and says where the file was cut.

:class:`SalvagedMcap` offers the little of ``rosbags.highlevel.AnyReader`` that
:mod:`stlctl.ros.reader` uses (``topics``, ``messages``, ``deserialize``, ``is2``,
``typestore``)."""

from __future__ import annotations

import mmap
import struct
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

MAGIC = b"\x89MCAP0\r\n"
_U16 = struct.Struct("<H")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")


class _Cut(Exception):
    """A record runs past the end of the data."""


@dataclass
class Channel:
    """An MCAP channel as a connection (``topic``, ``msgtype``, its ``msgdef`` text)."""

    id: int
    topic: str
    msgtype: str
    encoding: str
    msgdef: str
    msgdef_format: str
    msgcount: int = 0


@dataclass
class TopicInfo:
    msgtype: str | None
    msgcount: int
    connections: list[Channel] = field(default_factory=list)


def _string(buf: memoryview, off: int) -> tuple[str, int]:
    (n,) = _U32.unpack_from(buf, off)
    end = off + 4 + n
    if end > len(buf):
        raise _Cut
    return bytes(buf[off + 4 : end]).decode("utf-8"), end


def _scan(
    path: Path,
    magic: bytes,
    kind: str,
    owner: str,
    records: Callable[..., int],
) -> tuple[int, int]:
    """The file's size and the bytes read as complete records: the file mapped, its
    ``magic`` checked, then ``records(buf, len(magic), top=True)`` over the rest."""
    with path.open("rb") as fh:
        size = fh.seek(0, 2)
        if size < len(magic):
            raise ValueError(f"shorter than {owner} magic")
        with mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as mm:
            buf = memoryview(mm)
            try:
                if bytes(buf[: len(magic)]) != magic:
                    raise ValueError(f"not {kind} (bad magic)")
                return size, records(buf, len(magic), top=True)
            finally:
                buf.release()


class SalvagedMcap:
    """The schemas, channels and messages of an MCAP file's complete records."""

    is2 = True

    def __init__(self, path: Path) -> None:
        self.path = path
        self.schemas: dict[int, tuple[str, str, str]] = {}  # id -> name, encoding, data
        self.channels: dict[int, Channel] = {}
        self.messages_: list[tuple[int, int, bytes]] = []  # channel id, log time, data
        self.end = 0  # bytes of the file read as complete records
        self.size = 0
        self.typestore: Any = None
        self.size, self.end = _scan(path, MAGIC, "an MCAP file", "the MCAP", self._records)
        self._types()

    # ------------------------------------------------------------------ scanning

    def _records(self, buf: memoryview, pos: int, *, top: bool) -> int:
        """Parse records from ``pos``; the offset after the last complete one."""
        n = len(buf)
        while pos + 9 <= n:
            op = buf[pos]
            (length,) = _U64.unpack_from(buf, pos + 1)
            end = pos + 9 + length
            if end > n:
                break
            body = buf[pos + 9 : end]
            try:
                self._record(op, body)
            except (_Cut, struct.error, UnicodeDecodeError, KeyError):
                if top:
                    break  # a record spoilt in the cut: the ones before stand
                raise
            pos = end
            if op == 0x02:  # footer: the file was complete after all
                break
        return pos

    def _record(self, op: int, body: memoryview) -> None:
        if op == 0x03:  # schema
            (sid,) = _U16.unpack_from(body, 0)
            name, off = _string(body, 2)
            enc, off = _string(body, off)
            (n,) = _U32.unpack_from(body, off)
            data = bytes(body[off + 4 : off + 4 + n]).decode("utf-8")
            self.schemas[sid] = (name, enc, data)
        elif op == 0x04:  # channel
            cid, sid = struct.unpack_from("<HH", body, 0)
            topic, off = _string(body, 4)
            enc, off = _string(body, off)
            name, fmt, data = self.schemas[sid]
            self.channels.setdefault(cid, Channel(cid, topic, name, enc, data, fmt))
        elif op == 0x05:  # message
            (cid,) = _U16.unpack_from(body, 0)
            (log,) = _U64.unpack_from(body, 6)
            if cid in self.channels:
                self.messages_.append((cid, log, bytes(body[22:])))
                self.channels[cid].msgcount += 1
        elif op == 0x06:  # chunk
            compression, off = _string(body, 28)
            (n,) = _U64.unpack_from(body, off)
            if off + 8 + n > len(body):
                raise _Cut
            data = bytes(body[off + 8 : off + 8 + n])
            from rosbags.rosbag2.storage_mcap import DECOMPRESSORS

            if compression not in DECOMPRESSORS:
                raise ValueError(f"chunk compression {compression!r} is not known")
            raw = memoryview(DECOMPRESSORS[compression](data, _U64.unpack_from(body, 16)[0]))
            self._records(raw, 0, top=False)

    def _types(self) -> None:
        from rosbags.typesys import Stores, get_types_from_idl, get_types_from_msg, get_typestore

        typs: dict[str, Any] = {}
        for name, enc, data in self.schemas.values():
            if enc == "ros2msg":
                typs.update(get_types_from_msg(data, name))
            elif enc == "ros2idl":
                sep = "=" * 80 + "\n"
                if data.startswith(f"{sep}IDL: "):
                    for part in data.split(sep)[1:]:
                        typs.update(get_types_from_idl(part.split("\n", 1)[1]))
                else:
                    typs.update(get_types_from_idl(data))
        store = get_typestore(Stores.EMPTY)
        store.register(typs)
        self.typestore = store

    # ------------------------------------------------------------------ AnyReader's face

    @property
    def topics(self) -> dict[str, TopicInfo]:
        out: dict[str, TopicInfo] = {}
        for ch in self.channels.values():
            info = out.setdefault(ch.topic, TopicInfo(ch.msgtype, 0))
            if info.msgtype != ch.msgtype:
                info.msgtype = None
            info.msgcount += ch.msgcount
            info.connections.append(ch)
        return out

    def messages(self, connections: list[Channel]) -> Iterator[tuple[Channel, int, bytes]]:
        wanted = {c.id for c in connections}
        for cid, log, data in sorted(self.messages_, key=lambda m: m[1]):
            if cid in wanted:
                yield self.channels[cid], log, data

    def deserialize(self, raw: bytes, msgtype: str) -> object:
        return self.typestore.deserialize_cdr(raw, msgtype)

    def close(self) -> None:
        """Nothing to close: the file was read whole."""

    @property
    def note(self) -> str:
        n = len(self.messages_)
        return (
            f"the MCAP file ends early (no summary: a recording cut off?); judged on the "
            f"{n} complete message(s) in its first {self.end:,} of {self.size:,} bytes"
        )


_ROS1_MAGIC = b"#ROSBAG V2.0\n"


def _ros1_header(buf: memoryview, pos: int) -> tuple[dict[str, bytes], int]:
    """A ROS 1 record header (``u32`` length, then ``u32``-sized ``name=value`` fields) at
    ``pos``, and the offset after it; :class:`_Cut` when it runs past the data."""
    if pos + 4 > len(buf):
        raise _Cut
    (n,) = _U32.unpack_from(buf, pos)
    end = pos + 4 + n
    if end > len(buf):
        raise _Cut
    fields: dict[str, bytes] = {}
    off = pos + 4
    while off < end:
        (size,) = _U32.unpack_from(buf, off)
        if off + 4 + size > end:
            raise ValueError("a header field runs past its header")
        name, sep, value = bytes(buf[off + 4 : off + 4 + size]).partition(b"=")
        if not sep:
            raise ValueError("a header field without '='")
        fields[name.decode("utf-8")] = value
        off += 4 + size
    return fields, end


class SalvagedRos1:
    """The connections and messages of a ROS 1 bag's complete records, read in file order
    (record: header, ``u32`` data length, data; ``op`` 7 connection, 5 chunk of connections
    and messages, 2 message), without its index.  An uncompressed chunk cut off (the one
    being recorded) gives the complete messages before its cut."""

    is2 = False

    def __init__(self, path: Path) -> None:
        self.path = path
        self.channels: dict[int, Channel] = {}
        self.messages_: list[tuple[int, int, bytes]] = []  # connection id, time, data
        self.end = 0
        self.size = 0
        self.typestore: Any = None
        self.size, self.end = _scan(
            path, _ROS1_MAGIC, "a ROS 1 bag", "the ROS 1 bag", self._records
        )
        self._types()

    def _records(self, buf: memoryview, pos: int, *, top: bool) -> int:
        """Parse records from ``pos``; the offset after the last complete one."""
        while pos < len(buf):
            try:
                head, off = _ros1_header(buf, pos)
                if off + 4 > len(buf):
                    raise _Cut
                (n,) = _U32.unpack_from(buf, off)
                start, end = off + 4, off + 4 + n
                op = head["op"][0]
                if op == 0x05 and end > len(buf) and top:  # the chunk being recorded
                    if head.get("compression", b"none") == b"none":
                        self._records(buf[start:], 0, top=False)
                    break
                if end > len(buf):
                    raise _Cut
                self._record(op, head, buf[start:end])
            except (_Cut, struct.error, KeyError, IndexError, ValueError, UnicodeDecodeError):
                break  # a record spoilt in the cut: the ones before stand
            pos = end
        return pos

    def _record(self, op: int, head: dict[str, bytes], data: memoryview) -> None:
        if op == 0x07:  # connection
            (cid,) = _U32.unpack_from(head["conn"], 0)
            fields = self._fields(data)
            from rosbags.typesys.msg import normalize_msgtype

            typ = normalize_msgtype(fields["type"].decode("utf-8"))
            topic = head["topic"].decode("utf-8")
            msgdef = fields.get("message_definition", b"").decode("utf-8")
            self.channels.setdefault(cid, Channel(cid, topic, typ, "ros1", msgdef, "msg"))
        elif op == 0x02:  # message data
            (cid,) = _U32.unpack_from(head["conn"], 0)
            sec, nsec = struct.unpack_from("<II", head["time"], 0)
            if cid in self.channels:
                self.messages_.append((cid, sec * 1_000_000_000 + nsec, bytes(data)))
                self.channels[cid].msgcount += 1
        elif op == 0x05:  # chunk
            compression = head.get("compression", b"none").decode("utf-8")
            from rosbags.rosbag1.reader import decompressors

            if compression not in decompressors:
                raise ValueError(f"chunk compression {compression!r} is not known")
            raw = memoryview(decompressors[compression](bytes(data)))
            self._records(raw, 0, top=False)

    @staticmethod
    def _fields(data: memoryview) -> dict[str, bytes]:
        """A connection record's data: ``name=value`` fields without a length in front."""
        out: dict[str, bytes] = {}
        off = 0
        while off < len(data):
            (size,) = _U32.unpack_from(data, off)
            if off + 4 + size > len(data):
                raise _Cut
            name, _, value = bytes(data[off + 4 : off + 4 + size]).partition(b"=")
            out[name.decode("utf-8")] = value
            off += 4 + size
        return out

    def _types(self) -> None:
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore

        typs: dict[str, Any] = {}
        for ch in self.channels.values():
            if ch.msgdef:
                typs.update(get_types_from_msg(ch.msgdef, ch.msgtype))
        store = get_typestore(Stores.EMPTY)
        store.register(typs)
        self.typestore = store

    topics = SalvagedMcap.topics
    messages = SalvagedMcap.messages
    close = SalvagedMcap.close

    def deserialize(self, raw: bytes, msgtype: str) -> object:
        return self.typestore.deserialize_ros1(raw, msgtype)

    @property
    def note(self) -> str:
        n = len(self.messages_)
        return (
            f"the ROS 1 bag has no index (a recording cut off?); judged on the {n} complete "
            f"message(s) in its first {self.end:,} of {self.size:,} bytes"
        )


__all__ = ["SalvagedMcap", "SalvagedRos1"]
