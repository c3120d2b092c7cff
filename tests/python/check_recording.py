"""Independent reader check: an fdem recording read back with the Python `mcap`
package and the official `rerun-sdk` (pinned to the Rust crate's version).

    python3 check_recording.py rec.mcap rec.rrd curve.csv

Checks that the MCAP topology, frames and scalar rows are complete and equal the run's
curve.csv, and that the .rrd holds the same scalar rows and one mesh per frame.
Exits non-zero with a message on the first mismatch.
"""
import csv
import json
import sys

from mcap.reader import make_reader
from rerun.experimental import RrdReader


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def main(mcap_path, rrd_path, curve_path):
    topology, frames, rows = None, [], []
    with open(mcap_path, "rb") as f:
        reader = make_reader(f)
        topics = {c.topic: c for c in reader.get_summary().channels.values()}
        for topic in ("/fdem/topology", "/fdem/frame", "/fdem/scalars"):
            if topic not in topics:
                fail(f"{mcap_path}: no channel {topic}")
            if topics[topic].message_encoding != "json":
                fail(f"{topic}: encoding {topics[topic].message_encoding}")
        for _schema, channel, message in reader.iter_messages():
            data = json.loads(message.data)
            if channel.topic == "/fdem/topology":
                topology = data
            elif channel.topic == "/fdem/frame":
                frames.append(data)
            elif channel.topic == "/fdem/scalars":
                rows.append(data)
    if topology is None:
        fail("no topology")
    n_nodes = len(topology["nodes"])
    for fr in frames:
        if len(fr["x_m"]) != 2 * n_nodes:
            fail(f"frame at step {fr['step']}: {len(fr['x_m'])} coordinates for {n_nodes} nodes")
    with open(curve_path) as f:
        curve = list(csv.DictReader(f))
    if len(curve) != len(rows):
        fail(f"{len(rows)} scalar rows in MCAP, {len(curve)} rows in curve.csv")
    columns = [c for c in rows[0] if c not in ("step", "time_s")]
    worst = 0.0
    for r, c in zip(rows, curve):
        for k in columns:
            if k in c:
                a, b = float(r[k]), float(c[k])
                worst = max(worst, abs(a - b) / max(abs(b), 1e-30) if b != 0 else abs(a))
    if worst > 2e-6:  # curve.csv keeps 7 significant digits
        fail(f"MCAP scalars differ from curve.csv by {worst:.2e} (relative)")
    print(f"mcap: {n_nodes} nodes, {len(topology['triangles'])} triangles, "
          f"{len(frames)} frames, {len(rows)} rows equal curve.csv (worst {worst:.1e})")

    store = RrdReader(rrd_path).store()
    entities = set(store.schema().entity_paths())
    for e in ["/wall", "/cracks/broken", "/cracks/damaged"] + [f"/curves/{k}" for k in columns]:
        if e not in entities:
            fail(f"{rrd_path}: no entity {e}")
    chunks = store.stream().to_chunks()
    force = [k for k in columns if k.startswith("force")] or columns[:1]
    k = force[0]
    values, steps = [], []
    for ch in chunks:
        if str(ch.entity_path) == f"/curves/{k}":
            rb = ch.to_record_batch()
            steps += rb.column("step").to_pylist()
            values += [v[0] for v in rb.column("Scalars:scalars").to_pylist()]
    if len(values) != len(rows):
        fail(f"{rrd_path}: {len(values)} rows of {k}, MCAP has {len(rows)}")
    by_step = {int(r["step"]): float(r[k]) for r in rows}
    for s, v in zip(steps, values):
        if abs(v - by_step[s]) > 1e-9 * max(1.0, abs(v)):
            fail(f"{rrd_path}: {k} at step {s} is {v}, MCAP says {by_step[s]}")
    meshes = sum(ch.num_rows() if callable(ch.num_rows) else ch.num_rows
                 for ch in chunks if str(ch.entity_path) == "/wall")
    if meshes != len(frames):
        fail(f"{rrd_path}: {meshes} meshes for {len(frames)} frames")
    print(f"rrd: {len(entities)} entities, {len(values)} rows of {k} equal the MCAP, "
          f"{meshes} meshes")

    # the blueprint: the wall's 3D view beside the measures and the energies
    reader = RrdReader(rrd_path)
    blueprints = reader.blueprints()
    if len(blueprints) != 1:
        fail(f"{rrd_path}: {len(blueprints)} blueprints")
    views = {}
    for ch in reader.store(store=blueprints[0]).stream().to_chunks():
        rb = ch.to_record_batch()
        if "ViewBlueprint:display_name" in rb.schema.names:
            views[str(ch.entity_path)] = rb.column("ViewBlueprint:display_name").to_pylist()[0][0]
        if "ViewContents:query" in rb.schema.names:
            views[str(ch.entity_path)] = rb.column("ViewContents:query").to_pylist()[0]
    names = sorted(v for v in views.values() if isinstance(v, str))
    if names != ["energy (J)", "measures", "wall"]:
        fail(f"{rrd_path}: blueprint views {names}")
    queries = [q for q in views.values() if isinstance(q, list)]
    if not any(f"/curves/{k}" in q for q in queries):
        fail(f"{rrd_path}: no view shows /curves/{k}")
    print(f"rrd blueprint: views {', '.join(names)}")
    print("ok")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__)
        sys.exit(2)
    main(*sys.argv[1:])
