"""fdem.study on a real LocalCluster of two worker processes: the same results as the
serial run, and faults (a killed worker, a failing case, a client that goes away)."""
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import fdem
from conftest import DATA


def rows(out):
    """results.csv without its wall-time column, by case id."""
    with open(out / "results.csv", newline="") as f:
        table = list(csv.DictReader(f))
    for r in table:
        r.pop("wall_time_s")
    return {r["case"]: r for r in table}


def curves(out):
    return {d.name: (d / "curve.csv").read_bytes() for d in sorted((out / "cases").iterdir())}


def test_dask_gives_the_serial_results(client, tmp_path):
    serial = fdem.study(DATA / "grid.rhai", client="serial", out=tmp_path / "serial")
    dask = fdem.study(DATA / "grid.rhai", client=client, out=tmp_path / "dask")
    assert repr(serial).startswith("StudyResult(6 cases: 6 completed; ")
    assert len(serial.cases) == 6 and [c["id"] for c in dask.cases] == [c["id"] for c in serial.cases]
    assert rows(tmp_path / "dask") == rows(tmp_path / "serial")
    assert curves(tmp_path / "dask") == curves(tmp_path / "serial")
    assert (tmp_path / "dask" / "page.md").read_text() == (tmp_path / "serial" / "page.md").read_text()
    # the physics came through: the block slides only where push > mu
    t = dask.table()
    slides = dict(zip(zip(t["mu"], t["push"]), abs(t["peak slide_m"])))
    assert slides[(0.3, 0.7)] > 1e-3 and slides[(0.3, 0.45)] > 1e-4
    assert slides[(0.6, 0.45)] < 1e-5 and slides[(0.3, 0.2)] < 1e-5


def test_pages_go_where_asked(tmp_path):
    """``pages`` (``--pages``): the reduction's page in its own folder, the cases in ``out``,
    read back from there on a second call."""
    out, pages = tmp_path / "out", tmp_path / "pages"
    fdem.study(DATA / "grid.rhai", client="serial", out=out, pages=pages)
    assert (pages / "page.md").read_text().startswith("| mu | push | slide (m) |")
    assert not (out / "page.md").exists() and (out / "results.csv").exists()
    again = fdem.study(DATA / "grid.rhai", client="serial", out=out)
    assert (out / "page.md").read_text() == (pages / "page.md").read_text()
    assert len(again.cases) == 6


def test_archives_give_the_same_results(client, tmp_path):
    fdem.study(DATA / "grid.rhai", client="serial", out=tmp_path / "serial")
    fdem.study(DATA / "grid.rhai", client=client, out=tmp_path / "tar", files="archive")
    assert rows(tmp_path / "tar") == rows(tmp_path / "serial")
    assert curves(tmp_path / "tar") == curves(tmp_path / "serial")


def test_a_bisection_runs_round_by_round_on_the_cluster(client, tmp_path):
    r = fdem.study(DATA / "bisect.rhai", client=client, out=tmp_path / "b")
    fails, holds = r.brackets["push"]
    # Coulomb: the block slides above push = mu = 0.6 (at 0.6 it holds); 4 rounds from
    # [0.2, 1.0] leave 0.05
    assert holds <= 0.6 < fails and fails - holds == pytest.approx(0.05)
    assert (tmp_path / "b" / "bracket.txt").read_text() == f"{fails} {holds}"
    assert len(r.cases) == 4


def test_a_failing_case_is_a_row(client, tmp_path):
    r = fdem.study(DATA / "failing.rhai", client=client, out=tmp_path / "f")
    states = {c["params"][0][1]: (c["state"], c["message"]) for c in r.cases}
    assert states["0.7"][0] == "completed"
    state, message = states["-1.0"]
    assert state == "error" and "slide.rhai:6:" in message and "push must not be negative" in message
    assert rows(tmp_path / "f")[r.cases[1]["id"]]["end_state"] == "error"


def test_a_killed_worker_loses_no_case(cluster, client, tmp_path):
    out = tmp_path / "k"
    killed = []

    def kill_a_busy_worker():
        # six cases of 0.3–0.8 s on two workers: the first worker seen running one from
        # 0.3 s into the study on (the cases' length depends on the machine, so it looks
        # every 20 ms rather than at a fixed time, which missed them all when they ran fast)
        time.sleep(0.3)
        for _ in range(500):
            busy = [w for w, keys in client.processing().items() if keys]
            if busy:
                pid = client.run(os.getpid, workers=busy[:1])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append((busy[0], client.processing()[busy[0]]))
                return
            time.sleep(0.02)

    timer = threading.Thread(target=kill_a_busy_worker)
    timer.start()
    r = fdem.study(DATA / "grid.rhai", client=client, out=out, params={"duration": 2.0})
    timer.join()
    assert killed and killed[0][1], "the worker killed was running a case"
    assert len(r.cases) == 6 and len({c["id"] for c in r.cases}) == 6
    assert [c["state"] for c in r.cases] == ["completed"] * 6, r.cases
    assert sorted(rows(out)) == sorted(c["id"] for c in r.cases)
    assert sorted(curves(out)) == sorted(c["id"] for c in r.cases)
    # (a case whose result died with the worker after it finished is recomputed by Dask,
    # but its task finds the finished folder and returns at once)
    # and the answers are those of an undisturbed run
    fdem.study(DATA / "grid.rhai", client="serial", out=tmp_path / "s", params={"duration": 2.0})
    assert rows(out) == rows(tmp_path / "s")


def test_a_client_that_goes_away_leaves_its_cases_to_the_next(cluster, tmp_path):
    out = tmp_path / "c"
    code = (
        "import fdem, sys\n"
        "from distributed import Client\n"
        f"fdem.study({str(DATA / 'grid.rhai')!r}, client=Client({cluster.scheduler_address!r}), out={str(out)!r}, params={{'duration': 1.5}})\n"
    )
    # (run from tmp_path: from python/, its source folder fdem/ would shadow the package)
    first = subprocess.Popen([sys.executable, "-c", code], cwd=tmp_path)
    # let the first client submit its cases and see one finish, then kill it
    deadline = time.time() + 60
    while not list(out.glob("cases/*/case.json")) and time.time() < deadline:
        time.sleep(0.1)
    first.send_signal(signal.SIGKILL)
    first.wait()
    done_before = {m: m.stat().st_mtime_ns for m in out.glob("cases/*/case.json")}
    from distributed import Client

    with Client(cluster) as c:
        r = fdem.study(DATA / "grid.rhai", client=c, out=out, params={"duration": 1.5})
    assert [x["state"] for x in r.cases] == ["completed"] * 6
    assert sorted(rows(out)) == sorted(x["id"] for x in r.cases)
    # what the first client left finished is collected, not run again
    assert done_before and all(m.stat().st_mtime_ns == t for m, t in done_before.items())
    # and the answers are those of one client that stayed
    fdem.study(DATA / "grid.rhai", client="serial", out=tmp_path / "s", params={"duration": 1.5})
    assert rows(out) == rows(tmp_path / "s")


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match='files must be "shared" or "archive"'):
        fdem.study(DATA / "grid.rhai", client="serial", files="nfs")
    with pytest.raises(ValueError, match="client must be"):
        fdem.study(DATA / "grid.rhai", client="local")
    with pytest.raises(TypeError, match="client must be a distributed.Client"):
        fdem.study(DATA / "grid.rhai", client=42)
    with pytest.raises(FileNotFoundError, match="path: no such file"):
        fdem.study(tmp_path / "none.rhai", client="serial")
    bad = tmp_path / "typo.rhai"
    bad.write_text(f"let st = study({json.dumps(str(DATA / 'slide.rhai'))});\nst.grid(#{{ muu: [0.3] }});\n")
    with pytest.raises(fdem.FdemError, match="parameter `muu` is given"):
        fdem.study(bad, client="serial", out=tmp_path / "t")
