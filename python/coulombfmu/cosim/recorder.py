"""MCAP recorder: an observer of the master that writes outputs to an MCAP file.

- One topic per component (``/<component>``), protobuf-encoded with a schema
  generated from that component's recorded variables (one ``double`` field per
  variable, named ``r_1`` for ``r[1]``, ``body_1_F_2`` for ``body[1].F[2]``, plus
  ``time``), so Foxglove plots them by field name. The original variable names
  are kept in the channel metadata (``variables``, JSON) for :func:`results.load`.
- Craft poses on ``/tf`` as ``foxglove.FrameTransform`` with ``timestamp`` equal to
  ``log_time``, as the system declares them (``ssd.PoseSource``): parent ``H``
  (the Hill frame of the reference orbit), translation the craft's H-frame
  position, rotation the body axes in H, ``[HB] = [NH]^T [BN]^T`` from the
  N->B quaternion and the H-frame angle (identity where the system has no attitude).
- ``log_time`` in integer nanoseconds from the integer step count:
  ``t0_ns + k * step_ns``, never by accumulating floats.
- Written by Foxglove's SDK (``foxglove-sdk``: its MCAP writer is Rust, 1.3 us per message here against
  5.4 us for the pure-Python ``mcap`` writer, which a recorded day's 95,000 messages made the larger part of
  the run); zstd chunks with chunk and data-section CRCs. The component messages are protobuf written
  directly (:class:`DoublesEncoder`; the issue's measurement with mcap 1.6.0: protobuf keeps NaN, JSON
  does not). Files are read back with the ``mcap`` library (:mod:`results`).
- The master hands each step as one flat array of every recorded value (:meth:`McapRecorder.record`),
  laid out by :meth:`McapRecorder.bind`; no per-step dictionaries.
- Crash safety: ``flush()`` every ``flush_seconds`` of wall time finalizes the
  open chunk, so a killed run loses at most that much; ``close()`` (called in a
  ``finally`` by the master) writes the footer; :func:`results.recover` salvages
  the complete chunks of a file that has none.
"""

from __future__ import annotations

import json
import math
import re
import struct
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import foxglove
from foxglove.channels import FrameTransformChannel
from foxglove.mcap import MCAPWriteOptions
from foxglove.messages import FrameTransform, Quaternion, Timestamp, Vector3
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

from ..physics.rotations import quaternion_multiply_list


MCAP_MAGIC = b"\x89MCAP0\r\n"


def field_name(var: str) -> str:
    """Protobuf-safe field name of an FMU variable: body[1].F[2] -> body_1_F_2."""
    name = re.sub(r"[^A-Za-z0-9_]+", "_", var).strip("_")
    return name if name and not name[0].isdigit() else f"v_{name}"


def component_message(component: str, variables: list[str]):
    """A protobuf message class and its FileDescriptorSet for one component's variables."""
    fdp = descriptor_pb2.FileDescriptorProto(name=f"coulombfmu/{component}.proto", package="coulombfmu",
                                             syntax="proto3")
    msg = fdp.message_type.add(name=field_name(component) or "component")
    used = set()
    names = ["time"] + list(variables)
    for number, var in enumerate(names, start=1):
        fname = field_name(var) if var != "time" else "time"
        while fname in used:
            fname += "_"
        used.add(fname)
        msg.field.add(name=fname, number=number, type=descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
                      label=descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
    fds = descriptor_pb2.FileDescriptorSet(file=[fdp])
    return fds, f"coulombfmu.{msg.name}"


def field_tags(n: int) -> list[bytes]:
    """Protobuf wire tags of fields 1..n as 64-bit (wire type 1) fields: the varint of (number << 3) | 1."""
    tags = []
    for number in range(1, n + 1):
        key, out = (number << 3) | 1, bytearray()
        while key > 0x7F:
            out.append((key & 0x7F) | 0x80)
            key >>= 7
        out.append(key)
        tags.append(bytes(out))
    return tags


def encode_doubles(tags: list[bytes], values: list[float]) -> bytes:
    """The protobuf encoding of a message of double fields 1..n (what ``SerializeToString`` writes,
    zeros included), built directly (a test decodes it with protobuf)."""
    packed = struct.pack(f"<{len(values)}d", *values)
    return b"".join(tag + packed[8 * i: 8 * i + 8] for i, tag in enumerate(tags))


class DoublesEncoder:
    """:func:`encode_doubles` for a fixed field count, as the recorder's hot path: the tags are laid
    into a template once, and each message writes its doubles through two strided views (fields
    1-15 have one-byte tags, 16-2047 two-byte ones)."""

    def __init__(self, n: int):
        if n > 2047:
            raise ValueError("more than 2047 fields")
        self.n = n
        self.buffer = bytearray(encode_doubles(field_tags(n), [0.0] * n))
        k = min(n, 15)
        self.low = np.ndarray((k,), "<f8", buffer=self.buffer, offset=1, strides=(9,))
        self.high = np.ndarray((n - k,), "<f8", buffer=self.buffer, offset=9 * k + 2, strides=(10,)) \
            if n > k else None

    def encode(self, values) -> bytes:
        k = len(self.low)
        self.low[:] = values[:k]
        if self.high is not None:
            self.high[:] = values[k:]
        return bytes(self.buffer)

    def encode_row(self, t: float, row: np.ndarray) -> bytes:
        """:meth:`encode` of ``[t, *row]`` without building that list."""
        k = len(self.low)
        self.low[0] = t
        self.low[1:] = row[:k - 1]
        if self.high is not None:
            self.high[:] = row[k - 1:]
        return bytes(self.buffer)


def message_class(fds_bytes: bytes, full_name: str):
    fds = descriptor_pb2.FileDescriptorSet.FromString(fds_bytes)
    pool = descriptor_pool.DescriptorPool()
    for f in fds.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(full_name))


def _file_descriptor_set(descriptor) -> bytes:
    """FileDescriptorSet of a compiled message and all its dependencies."""
    files, seen = [], set()

    def visit(fd):
        if fd.name in seen:
            return
        seen.add(fd.name)
        for dep in fd.dependencies:
            visit(dep)
        proto = descriptor_pb2.FileDescriptorProto()
        fd.CopyToProto(proto)
        files.append(proto)
    visit(descriptor.file)
    return descriptor_pb2.FileDescriptorSet(file=files).SerializeToString()


@dataclass
class Pose:
    """A declared pose resolved to recorded values: position (component, [x, y, z] vars in H),
    the H-frame angle about N z (component, var) and the N->B quaternion (component, [4 vars])."""

    frame: str
    position: tuple[str, list[str]]
    angle: tuple[str, str] | None = None
    attitude: tuple[str, list[str]] | None = None

    @classmethod
    def from_source(cls, src) -> "Pose":
        def split(name):
            comp, var = name.split(".", 1)
            return comp, var
        pc, pv = split(src.position)
        att = None
        if src.attitude:
            ac, av = split(src.attitude)
            att = (ac, [f"{av}[{i}]" for i in (1, 2, 3, 4)])
        return cls(src.frame, (pc, [f"{pv}[{i}]" for i in (1, 2, 3)]), split(src.angle) if src.angle else None, att)

    def variables(self) -> list[tuple[str, str]]:
        out = [(self.position[0], n) for n in self.position[1]]
        if self.angle:
            out.append(self.angle)
        if self.attitude:
            out += [(self.attitude[0], n) for n in self.attitude[1]]
        return out

    def rotation_HB(self, q_BN: list[float] | None, th: float) -> tuple[float, float, float, float]:
        """(w, x, y, z) of the rotation taking body components to H components, from the N->B quaternion
        (None: the system has no attitude) and the H-frame angle [rad]."""
        if q_BN is None:
            return 1.0, 0.0, 0.0, 0.0
        norm = math.sqrt(sum(x * x for x in q_BN))
        # FrameTransform.rotation is the active rotation taking body components to H ones, [HB]; the
        # quaternion whose (passive) DCM is [HB]^T = [BH] = [BN][NH] is exactly that rotation:
        # q_BH = q_BN (x) q_NH with [NH] = R3(-theta), q_NH = (cos theta/2, 0, 0, -sin theta/2)
        q = quaternion_multiply_list([x / norm for x in q_BN], [math.cos(0.5 * th), 0.0, 0.0, -math.sin(0.5 * th)])
        return tuple(q) if q[0] >= 0.0 else tuple(-x for x in q)


class McapRecorder:
    """Writes the recorded components and poses of a run; :meth:`bind` once, then :meth:`record` per step."""

    def __init__(self, path: Path, variables: dict[str, list[str]], poses: list[Pose] = (),
                 start_time: float = 0.0, step: float = 1.0, interval: int = 1, flush_seconds: float = 2.0,
                 metadata: dict | None = None):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.variables = variables
        self.poses = list(poses)
        self.t0_ns = int(round(start_time * 1e9))
        self.step_ns = int(round(step * 1e9))
        self.interval = max(1, int(interval))
        self.flush_seconds = flush_seconds
        # a context of its own: channels of another recording in this process never reach this file
        self._context = foxglove.Context()
        # the SDK writes through this file object, so that an I/O error keeps its errno and message (the
        # SDK's own error says only "I/O error from writing")
        self._file = _ReportingFile(open(self.path, "wb"))
        self.writer = None
        try:
            self.writer = foxglove.open_mcap(self._file, context=self._context,
                                             writer_options=MCAPWriteOptions(calculate_chunk_crcs=True,
                                                                             calculate_data_section_crc=True))
            if metadata:
                self.writer.write_metadata("coulombfmu", {k: str(v) for k, v in metadata.items()})
        except Exception as exc:
            self._abandon()
            raise self._file.error or exc from None
        self.channels = {}
        for comp, names in variables.items():
            fds, full = component_message(comp, names)
            data = fds.SerializeToString()
            cls = message_class(data, full)
            channel = foxglove.Channel(f"/{comp}", schema=foxglove.Schema(name=full, encoding="protobuf", data=data),
                                       message_encoding="protobuf", context=self._context,
                                       metadata={"variables": json.dumps(names)})
            self.channels[comp] = (channel, DoublesEncoder(len(cls.DESCRIPTOR.fields)))
        self.tf_channel = FrameTransformChannel("/tf", context=self._context) if self.poses else None
        self._layout = None
        self._last_flush = time.monotonic()
        self.messages = 0

    def bind(self, index: dict[str, dict[str, int]]) -> None:
        """Where each recorded variable sits in the array :meth:`record` gets: ``index[comp][var]``."""
        layout = []
        for comp, names in self.variables.items():
            idx = np.array([index[comp][n] for n in names], dtype=np.intp)
            whole = len(idx) > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + len(idx)))
            layout.append((self.channels[comp], slice(int(idx[0]), int(idx[0]) + len(idx)) if whole else idx))
        poses = []
        for pose in self.poses:
            comp, names = pose.position
            position = [index[comp][n] for n in names]
            angle = index[pose.angle[0]][pose.angle[1]] if pose.angle else None
            attitude = [index[pose.attitude[0]][n] for n in pose.attitude[1]] if pose.attitude else None
            poses.append((pose, position, angle, attitude))
        self._layout, self._poses = layout, poses
        self._rows_of, self._rows = None, []

    def record(self, k: int, values: np.ndarray, force: bool = False) -> None:
        """Record step k (time t0 + k h) if it falls on the output interval (or ``force``), from the flat
        array of values :meth:`bind` described."""
        if k % self.interval and not force:
            return
        t_ns = self.t0_ns + k * self.step_ns
        t = t_ns / 1e9
        if self._rows_of is not values:             # the master hands the same array every step: views once
            self._rows = [(channel.base, encoder, values[where]) for (channel, encoder), where in self._layout]
            self._rows_of = values
        for base, encoder, row in self._rows:
            # the channel's native half, skipping the Python wrapper's type dispatch (the data is bytes)
            base.log(encoder.encode_row(t, row), t_ns, None)
        self.messages += len(self._layout)
        for pose, position, angle, attitude in self._poses:
            th = float(values[angle]) if angle is not None else 0.0
            w, x, y, z = pose.rotation_HB([float(values[i]) for i in attitude] if attitude else None, th)
            px, py, pz = (float(values[i]) for i in position)
            self.tf_channel.log(FrameTransform(timestamp=Timestamp(sec=t_ns // 1_000_000_000,
                                                                   nsec=t_ns % 1_000_000_000),
                                               parent_frame_id="H", child_frame_id=pose.frame,
                                               translation=Vector3(x=px, y=py, z=pz),
                                               rotation=Quaternion(x=x, y=y, z=z, w=w)), log_time=t_ns)
            self.messages += 1
        now = time.monotonic()
        if now - self._last_flush > self.flush_seconds:
            self._call(self.writer.flush)
            self._last_flush = now

    def _call(self, fn, *args):
        """An SDK call whose failure is re-raised as the underlying OSError (e.g. a full disk)."""
        try:
            return fn(*args)
        except RuntimeError as exc:
            raise self._file.error or exc from None

    def _abandon(self) -> None:
        """Drop the writer after a failure: closed now, not when the interpreter shuts down (the SDK then
        can no longer report its error)."""
        if self.writer is not None:
            try:
                self.writer.close()
            except Exception:
                pass
            self.writer = None
        self._file.close()

    def close(self) -> None:
        try:
            self._call(self.writer.close)
        except Exception:
            self._abandon()
            raise
        self.writer = None
        self._file.close()


class _ReportingFile:
    """A binary file for the SDK's writer that remembers the first OSError of a write."""

    def __init__(self, f):
        self._f, self.error = f, None

    def write(self, data) -> int:
        try:
            return self._f.write(data)
        except OSError as exc:
            self.error = self.error or exc
            raise

    def seek(self, offset: int, whence: int = 0) -> int:
        return self._f.seek(offset, whence)

    def flush(self) -> None:
        try:
            self._f.flush()
        except OSError as exc:
            self.error = self.error or exc
            raise

    def tell(self) -> int:
        return self._f.tell()

    def close(self) -> None:
        try:
            self._f.close()
        except OSError as exc:
            self.error = self.error or exc
