"""Foxglove check: every message on /foxglove/scene of an fdem recording, read with the
Python `mcap` package, validates against Foxglove's published JSON schema of
foxglove.SceneUpdate, and draws what the frame holds.

    python3 check_foxglove.py rec.mcap SceneUpdate.json

Exits non-zero with a message on the first failure.
"""
import json
import sys

import jsonschema
from mcap.reader import make_reader


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def main(mcap_path, schema_path):
    with open(schema_path) as f:
        schema = json.load(f)
    validator = jsonschema.Draft7Validator(schema)
    scenes, frames, topology = [], 0, None
    with open(mcap_path, "rb") as f:
        reader = make_reader(f)
        channels = {c.topic: c for c in reader.get_summary().channels.values()}
        schemas = reader.get_summary().schemas
        if "/foxglove/scene" not in channels:
            fail("no /foxglove/scene channel")
        ch = channels["/foxglove/scene"]
        if ch.message_encoding != "json":
            fail(f"/foxglove/scene: encoding {ch.message_encoding}")
        sch = schemas[ch.schema_id]
        if sch.name != "foxglove.SceneUpdate" or sch.encoding != "jsonschema":
            fail(f"/foxglove/scene: schema {sch.name} ({sch.encoding})")
        for _s, channel, message in reader.iter_messages():
            if channel.topic == "/foxglove/scene":
                msg = json.loads(message.data)
                errors = sorted(validator.iter_errors(msg), key=lambda e: list(e.path))
                if errors:
                    e = errors[0]
                    fail(f"scene at {message.log_time} ns: {'/'.join(map(str, e.path))}: {e.message}")
                scenes.append(msg)
            elif channel.topic == "/fdem/frame":
                frames += 1
            elif channel.topic == "/fdem/topology":
                topology = json.loads(message.data)
    if len(scenes) != frames or not scenes:
        fail(f"{len(scenes)} scene updates for {frames} frames")
    n_tri = len(topology["triangles"])
    for s in scenes:
        wall = next(e for e in s["entities"] if e["id"] == "wall")
        tri = wall["triangles"][0]
        if len(tri["points"]) != 3 * n_tri or len(tri["colors"]) != 3 * n_tri:
            fail(f"wall: {len(tri['points'])} points for {n_tri} triangles")
    print(f"foxglove: {len(scenes)} scene updates of {n_tri} triangles valid against {schema_path}")
    print("ok")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    main(*sys.argv[1:])
