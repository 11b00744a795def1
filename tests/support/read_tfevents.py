#!/usr/bin/python3
"""An event-file reader independent of dppo's writer: protoc's Python classes for
proto/tensorboard/event.proto, TFRecord framing and CRC-32C checks of its own (python3-crc32c).
Prints one JSON object per scalar ({"file", "step", "tag", "value"}) of every
events.out.tfevents.* file in RUN_DIR; exits 1 naming the file and offset on a damaged record.
    read_tfevents.py RUN_DIR"""
import glob
import importlib
import json
import os
import struct
import subprocess
import sys
import tempfile

import crc32c

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "proto")


def event_class():
    out = tempfile.mkdtemp(prefix="tfevents_py_")
    subprocess.run(["protoc", f"--proto_path={SOURCE}", f"--python_out={out}",
                    "tensorboard/event.proto"], check=True)
    sys.path.insert(0, out)
    return importlib.import_module("tensorboard.event_pb2").Event


def masked(data):
    crc = crc32c.crc32c(data)
    return ((((crc >> 15) | (crc << 17)) & 0xFFFFFFFF) + 0xA282EAD8) & 0xFFFFFFFF


def records(path):
    with open(path, "rb") as f:
        blob = f.read()
    offset = 0
    while offset < len(blob):
        header = blob[offset:offset + 12]
        if len(header) < 12:
            raise ValueError(f"{path}: truncated header at byte {offset}")
        (length,) = struct.unpack("<Q", header[:8])
        (length_crc,) = struct.unpack("<I", header[8:])
        if masked(header[:8]) != length_crc:
            raise ValueError(f"{path}: length checksum mismatch at byte {offset}")
        data = blob[offset + 12:offset + 12 + length]
        footer = blob[offset + 12 + length:offset + 16 + length]
        if len(data) < length or len(footer) < 4:
            raise ValueError(f"{path}: truncated record at byte {offset}")
        if masked(data) != struct.unpack("<I", footer)[0]:
            raise ValueError(f"{path}: data checksum mismatch at byte {offset}")
        yield data
        offset += 16 + length


def main(run_dir):
    Event = event_class()
    for path in sorted(glob.glob(os.path.join(run_dir, "events.out.tfevents.*"))):
        for i, data in enumerate(records(path)):
            event = Event.FromString(data)
            if i == 0:
                if event.file_version != "brain.Event:2":
                    raise ValueError(f"{path}: first event is not the file version")
                continue
            for value in event.summary.value:
                print(json.dumps({"file": os.path.basename(path), "step": event.step,
                                  "tag": value.tag, "value": value.simple_value}))


if __name__ == "__main__":
    try:
        main(sys.argv[1])
    except ValueError as error:
        print(error, file=sys.stderr)
        sys.exit(1)
