"""MCAP recorder: an observer of the master that writes outputs to an MCAP file.

- One topic per component (``/<component>``), protobuf-encoded with a schema
  generated from that component's recorded variables (one ``double`` field per
  variable, named ``r_1`` for ``r[1]``, ``body_1_F_2`` for ``body[1].F[2]``, plus
  ``time``), so Foxglove plots them by field name. The original variable names
  are kept in the channel metadata (``variables``, JSON) for :func:`results.load`.
- Craft poses on ``/tf`` as ``foxglove.FrameTransform`` (parent ``world``, the
  common frame of the positions) with ``timestamp`` equal to ``log_time``.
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
import re
import time
from dataclasses import dataclass
from pathlib import Path

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.writer import CompressionType, Writer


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
    """Where a body's pose comes from: position (component, [x, y, z] vars) and optional attitude."""

    frame: str
    position: tuple[str, list[str]]
    attitude: tuple[str, list[str]] | None = None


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
        self.writer = Writer(self._file, compression=CompressionType.ZSTD)
        self.writer.start(profile="", library="coulombfmu")
        if metadata:
            self.writer.add_metadata("coulombfmu", {k: str(v) for k, v in metadata.items()})
        self.channels = {}
        for comp, names in variables.items():
            fds, full = component_message(comp, names)
            schema = self.writer.register_schema(full, "protobuf", fds.SerializeToString())
            cls = message_class(fds.SerializeToString(), full)
            fields = [f.name for f in cls.DESCRIPTOR.fields]
            ch = self.writer.register_channel(f"/{comp}", "protobuf", schema,
                                              metadata={"variables": json.dumps(names)})
            self.channels[comp] = (ch, cls, fields)
        self.tf_channel = None
        if self.poses:
            from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
            self._tf = FrameTransform
            schema = self.writer.register_schema(FrameTransform.DESCRIPTOR.full_name, "protobuf",
                                                 _file_descriptor_set(FrameTransform.DESCRIPTOR))
            self.tf_channel = self.writer.register_channel("/tf", "protobuf", schema)
        self._last_flush = time.monotonic()
        self.messages = 0

    def record(self, k: int, values: dict[str, dict[str, float]]) -> None:
        """Record step k (time t0 + k h) if it falls on the output interval; ``values[comp][var]``."""
        if k % self.interval:
            return
        t_ns = self.t0_ns + k * self.step_ns
        t = t_ns / 1e9
        for comp, (ch, cls, fields) in self.channels.items():
            vals = values[comp]
            msg = cls()
            setattr(msg, "time", t)
            for fname, var in zip(fields[1:], self.variables[comp]):
                setattr(msg, fname, float(vals[var]))
            self.writer.add_message(ch, log_time=t_ns, data=msg.SerializeToString(), publish_time=t_ns, sequence=k)
            self.messages += 1
        for pose in self.poses:
            ft = self._tf()
            ft.timestamp.FromNanoseconds(t_ns)
            ft.parent_frame_id = "world"
            ft.child_frame_id = pose.frame
            comp, names = pose.position
            ft.translation.x, ft.translation.y, ft.translation.z = (float(values[comp][n]) for n in names)
            if pose.attitude:
                acomp, q = pose.attitude
                # q is the N->B Euler-parameter set (scalar first); read as an active rotation it maps
                # body axes into the parent frame, which is what FrameTransform.rotation means.
                ft.rotation.w, ft.rotation.x, ft.rotation.y, ft.rotation.z = (float(values[acomp][n]) for n in q)
            else:
                ft.rotation.w = 1.0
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
