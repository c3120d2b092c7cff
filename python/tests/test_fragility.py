"""examples/fragility.py, small: four short runs of seeded dry-stone walls on the cluster."""
import json
import subprocess
import sys

from conftest import ROOT


def test_the_fragility_example_runs_on_the_cluster(cluster, tmp_path):
    out = tmp_path / "fragility"
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "fragility.py"), "--small", "--scheduler", cluster.scheduler_address, "--out", str(out)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    timing = json.loads((out / "timing.json").read_text())
    assert timing["cases"] == 4 and timing["states"] == {"completed": 4}, timing
    page = (out / "fragility.md").read_text()
    assert "| 0.1000 | 0 of 2 | 0 |" in page and "| 2.000 | 2 of 2 | 1.000 |" in page, page
    assert (out / "fragility.png").stat().st_size > 10_000
    # the outcomes are physics, not chance: at 0.1 g, below the stones' friction (μ = 0.62)
    # and their rocking threshold (width/height > 1), nothing moves relative to the
    # ground; at 2 g the courses slide off one another
    drifts = [line.split("|")[3].strip() for line in page.splitlines() if line.startswith("| 0.1000 | 20")]
    assert len(drifts) == 2 and all(float(d) < 1e-5 for d in drifts), drifts
