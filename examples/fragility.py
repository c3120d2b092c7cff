"""A fragility curve of a free-standing dry-stone wall, its cases run on Dask.

The study is studies/fragility.rhai: walls of seeded random stone layouts (stdlib
`stone::courses`, through scripts/seismic_wall.rhai) shaken by a synthetic record scaled
to each PGA; a wall has collapsed when its top drifted, relative to the ground, by more
than a tenth of its height. fdem declares the cases, Dask runs them, and the study's
reduction fits the lognormal curve by maximum likelihood and writes the page
``OUT/fragility.md`` with ``fragility.png``.

    python examples/fragility.py                      # a LocalCluster on this machine
    python examples/fragility.py --scheduler tcp://host:8786
    python examples/fragility.py --small              # the tests' version: 4 short runs

Run again with the same --out and the finished cases are read back, not rerun.
"""
from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import fdem

ROOT = Path(__file__).resolve().parents[1]
SMALL = {"seeds": 2, "pgas": [0.1, 2.0], "height": 0.45, "duration": 2.5}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="LocalCluster worker processes")
    ap.add_argument("--out", default="out/fragility", help="the study's folder")
    ap.add_argument("--small", action="store_true", help="two walls at two PGAs, 2.5 s of shaking")
    ap.add_argument("--seeds", type=int, help="stone layouts per PGA")
    a = ap.parse_args()
    params = dict(SMALL) if a.small else {}
    if a.seeds:
        params["seeds"] = a.seeds

    from distributed import Client, LocalCluster

    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    workers = len(client.scheduler_info()["workers"])
    start = time.perf_counter()
    try:
        result = fdem.study(ROOT / "studies" / "fragility.rhai", client=client, params=params, out=a.out, progress=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall = time.perf_counter() - start
    cpu = sum(
        json.loads((Path(c["dir"]) / "summary.json").read_text()).get("wall_time_s", 0.0)
        for c in result.cases
        if (Path(c["dir"]) / "summary.json").is_file()
    )
    states = [c["state"] for c in result.cases]
    summary = {
        "cases": len(result.cases),
        "states": {s: states.count(s) for s in sorted(set(states))},
        "workers": workers,
        "wall_time_s": round(wall, 1),
        "sum_of_case_times_s": round(cpu, 1),
    }
    fit = result.out / "fit.csv"
    if fit.is_file():
        names, values = fit.read_text().splitlines()[:2]
        summary["fit"] = dict(zip(names.split(","), map(float, values.split(","))))
    (result.out / "timing.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    print(f"page: {result.out / 'fragility.md'}")


if __name__ == "__main__":
    main()
