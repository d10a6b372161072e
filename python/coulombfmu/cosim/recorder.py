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
- Encoding: protobuf (the issue's measurement with mcap 1.6.0: about 150k msg/s
  and NaN kept, versus 68k msg/s and NaN turned into invalid JSON); zstd chunks.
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
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.writer import CompressionType, Writer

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

    def rotation_HB(self, values) -> tuple[float, float, float, float]:
        """(w, x, y, z) of the rotation taking body components to H components."""
        if self.attitude is None:
            return 1.0, 0.0, 0.0, 0.0
        comp, names = self.attitude
        q_BN = [float(values[comp][n]) for n in names]
        norm = math.sqrt(sum(x * x for x in q_BN))
        th = values[self.angle[0]][self.angle[1]] if self.angle else 0.0
        # FrameTransform.rotation is the active rotation taking body components to H ones, [HB]; the
        # quaternion whose (passive) DCM is [HB]^T = [BH] = [BN][NH] is exactly that rotation:
        # q_BH = q_BN (x) q_NH with [NH] = R3(-theta), q_NH = (cos theta/2, 0, 0, -sin theta/2)
        q = quaternion_multiply_list([x / norm for x in q_BN], [math.cos(0.5 * th), 0.0, 0.0, -math.sin(0.5 * th)])
        return tuple(q) if q[0] >= 0.0 else tuple(-x for x in q)


class McapRecorder:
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
        self._file = open(self.path, "wb")
        # data-section CRC as well as chunk CRCs: results.load refuses a file with any damaged byte
        self.writer = Writer(self._file, compression=CompressionType.ZSTD, enable_data_crcs=True)
        self.writer.start(profile="", library="coulombfmu")
        if metadata:
            self.writer.add_metadata("coulombfmu", {k: str(v) for k, v in metadata.items()})
        self.channels = {}
        self._encoders = {}
        for comp, names in variables.items():
            fds, full = component_message(comp, names)
            schema = self.writer.register_schema(full, "protobuf", fds.SerializeToString())
            cls = message_class(fds.SerializeToString(), full)
            fields = [f.name for f in cls.DESCRIPTOR.fields]
            ch = self.writer.register_channel(f"/{comp}", "protobuf", schema,
                                              metadata={"variables": json.dumps(names)})
            self.channels[comp] = (ch, cls, fields)
            self._encoders[comp] = DoublesEncoder(len(fields))
        self.tf_channel = None
        if self.poses:
            from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
            self._tf = FrameTransform
            schema = self.writer.register_schema(FrameTransform.DESCRIPTOR.full_name, "protobuf",
                                                 _file_descriptor_set(FrameTransform.DESCRIPTOR))
            self.tf_channel = self.writer.register_channel("/tf", "protobuf", schema)
        self._last_flush = time.monotonic()
        self.messages = 0

    def record(self, k: int, values: dict[str, dict[str, float]], force: bool = False) -> None:
        """Record step k (time t0 + k h) if it falls on the output interval (or ``force``); ``values[comp][var]``."""
        if k % self.interval and not force:
            return
        t_ns = self.t0_ns + k * self.step_ns
        t = t_ns / 1e9
        for comp, (ch, cls, fields) in self.channels.items():
            vals = values[comp]
            data = self._encoders[comp].encode([t] + [float(vals[var]) for var in self.variables[comp]])
            self.writer.add_message(ch, log_time=t_ns, data=data, publish_time=t_ns, sequence=k)
            self.messages += 1
        for pose in self.poses:
            ft = self._tf()
            ft.timestamp.FromNanoseconds(t_ns)
            ft.parent_frame_id = "H"
            ft.child_frame_id = pose.frame
            comp, names = pose.position
            ft.translation.x, ft.translation.y, ft.translation.z = (float(values[comp][n]) for n in names)
            ft.rotation.w, ft.rotation.x, ft.rotation.y, ft.rotation.z = pose.rotation_HB(values)
            self.writer.add_message(self.tf_channel, log_time=t_ns, data=ft.SerializeToString(), publish_time=t_ns)
            self.messages += 1
        now = time.monotonic()
        if now - self._last_flush > self.flush_seconds:
            self.writer.flush()
            self._file.flush()
            self._last_flush = now

    def close(self) -> None:
        try:
            self.writer.finish()
        finally:
            self._file.close()
