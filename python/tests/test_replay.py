"""fdem.replay: a recording as numpy arrays."""
import numpy as np
import pytest

import fdem
from conftest import DATA, ROOT


def test_a_recording_gives_topology_frames_and_histories(tmp_path):
    rec = tmp_path / "r.mcap"
    run = fdem.run(ROOT / "scripts" / "pushover.rhai", out=tmp_path / "p", record=rec, max_steps=20000)
    r = fdem.replay(rec)
    n, t, c = len(r.nodes), len(r.triangles), len(r.crack_elements)
    assert r.nodes.shape == (n, 2) and r.triangles.shape == (t, 3) and r.crack_elements.shape == (c, 4)
    assert r.triangles.max() < n and r.crack_elements.max() < n
    assert len(r.triangle_block) == t and r.triangle_block.max() < len(r.blocks)
    assert r.crack_between_blocks.dtype == bool and 0 < r.crack_between_blocks.sum() < c
    f = len(r)
    assert f > 2 and r.positions.shape == (f, n, 2) and r.damage.shape == (f, c) and r.broken.shape == (f, c)
    assert r.stress.shape in ((f, t, 3), (0, t, 3))
    first, last = r[0], r[-1]
    assert last.step == run.summary["steps"] or last.step <= run.summary["steps"]
    assert np.all(np.diff(r.times) > 0)
    # the first frame is the reference mesh to single precision; the wall moved by the end
    assert np.abs(first.positions - r.nodes).max() < 1e-4
    assert np.abs(r.displacement(-1)).max() > 1e-4
    assert ((r.damage >= 0) & (r.damage <= 1)).all()
    # the scalar histories are the curve's rows
    hist = r.scalars["force_N"]
    assert abs(hist[-1] - run["force_N"][-1]) <= 1e-6 * max(1.0, abs(run["force_N"][-1]))
    with pytest.raises(IndexError, match="out of range"):
        r.frame(f)


def test_a_truncated_recording_is_an_error_naming_it(tmp_path):
    rec = tmp_path / "r.mcap"
    fdem.run(DATA / "slide.rhai", out=tmp_path / "s", record=rec)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(rec.read_bytes()[:200])
    with pytest.raises(fdem.FdemError, match="cut.mcap"):
        fdem.replay(cut)
