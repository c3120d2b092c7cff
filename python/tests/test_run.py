"""fdem.run, fdem.check and fdem.api as a Python user meets them."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import fdem
from conftest import DATA, ROOT

SLIDE = DATA / "slide.rhai"
G = 9.81


def test_a_run_gives_numpy_columns_and_the_closed_form_slide(tmp_path):
    r = fdem.run(SLIDE, params={"mu": 0.3, "push": 0.7, "duration": 0.05}, out=tmp_path / "r")
    assert isinstance(r, fdem.Run)
    assert r.end_state == "completed" and r.reason == ""
    assert r.path == tmp_path / "r" and (r.path / "curve.csv").is_file()
    assert {"step", "time_s", "slide_m", "kinetic_J"} <= set(r.columns)
    x = r["slide_m"]
    assert isinstance(x, np.ndarray) and x.dtype == np.float64 and len(x) > 10
    # Newton with Coulomb friction: x = (push − mu) g t² / 2 over the 0.05 s push
    expected = 0.5 * (0.7 - 0.3) * G * 0.05**2
    assert abs(x[-1] - expected) < 0.02 * expected, (x[-1], expected)
    assert r.peak("slide_m") == x[np.argmax(np.abs(x))]
    assert r.summary["steps"] == r["step"][-1] and r.summary["end_state"] == "completed"
    assert repr(r).startswith("Run('run1', completed, ") and len(repr(r)) < 200
    with pytest.raises(KeyError, match="did you mean slide_m"):
        r.peak("slid_m")


def test_parameters_keep_their_python_values(tmp_path):
    # a block that sticks: push below friction, for every way of writing the values
    for params in ({"mu": 0.6, "push": 0.3}, {"mu": "0.6", "push": "0.5*0.6"}, {"mu": np.float64(0.6), "push": 0.3}):
        r = fdem.run(SLIDE, params=params | {"duration": 0.01}, out=tmp_path / "p")
        assert abs(r.peak("slide_m")) < 1e-5, params


def test_threads_do_not_change_the_answer(tmp_path):
    a = fdem.run(SLIDE, threads=1, out=tmp_path / "a")
    b = fdem.run(SLIDE, threads=2, out=tmp_path / "b")
    for name in a.columns:
        assert np.array_equal(a[name], b[name]), name


def test_nothing_prints_and_progress_reaches_the_end(tmp_path, capfd):
    seen = []
    fdem.run(SLIDE, params={"duration": 0.5, "push": 0.2}, out=tmp_path / "q", progress=lambda run, f, step: seen.append((run, f, step)))
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert seen and seen[-1][0] == 1
    fractions = [f for _, f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] > 0.9


def test_a_parameter_the_scene_never_reads_is_refused_before_the_run(tmp_path):
    with pytest.raises(fdem.FdemError, match="parameter `mue` is given but the script never reads"):
        fdem.run(SLIDE, params={"mue": 0.3}, out=tmp_path / "t")
    assert not (tmp_path / "t" / "curve.csv").exists()


def test_script_errors_carry_file_line_col(tmp_path):
    bad = tmp_path / "bad.rhai"
    bad.write_text("let s = scene();\nlet x = s.nothing(3);\n")
    with pytest.raises(fdem.ScriptError) as e:
        fdem.run(bad, out=tmp_path / "b")
    assert (e.value.file, e.value.line, e.value.col) == (str(bad), 2, 11)
    assert str(e.value).startswith(f"{bad}:2:11: ")
    with pytest.raises(fdem.ScriptError, match="push must not be negative"):
        fdem.run(SLIDE, params={"push": -1.0}, out=tmp_path / "b")


@pytest.mark.parametrize(
    "kwargs, error, text",
    [
        ({"threads": 0}, ValueError, "threads must be at least 1"),
        ({"threads": "2"}, TypeError, "threads must be an int"),
        ({"params": [("mu", 1)]}, TypeError, "params must be a dict"),
        ({"params": {"mu": float("nan")}}, ValueError, r"params\['mu'\] must be a finite number"),
        ({"params": {"mu": object()}}, TypeError, r"params\['mu'\] must be a number"),
        ({"record": "x.txt"}, ValueError, "record must be an .mcap file"),
        ({"max_steps": -3}, ValueError, "max_steps must be at least 1"),
        ({"progress": 3}, TypeError, "progress must be"),
        ({"out": 5}, TypeError, "out must be a path"),
    ],
)
def test_bad_arguments_name_the_argument(kwargs, error, text, tmp_path):
    kwargs.setdefault("out", tmp_path / "x")
    with pytest.raises(error, match=text):
        fdem.run(SLIDE, **kwargs)


def test_a_missing_script_is_file_not_found():
    with pytest.raises(FileNotFoundError, match="script: no such file"):
        fdem.run("nowhere.rhai")


def test_a_long_run_releases_the_gil(tmp_path):
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    fdem.run(SLIDE, params={"duration": 1.0, "push": 0.2}, out=tmp_path / "g")
    wall = time.perf_counter() - start
    stop.set()
    t.join()
    # the counting thread ran throughout (≈ 1 tick per ms; far fewer if the run held the GIL)
    assert wall > 0.3 and ticks > 0.3 * wall * 1000, (ticks, wall)


def test_ctrl_c_raises_within_a_second_and_leaves_a_valid_recording(tmp_path):
    # a process started in the background by a non-interactive shell ignores SIGINT, and
    # Python then installs no handler: the user's Ctrl-C is what this test is about
    signal.signal(signal.SIGINT, signal.default_int_handler)
    rec = tmp_path / "rec.mcap"
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        fdem.run(SLIDE, params={"duration": 30.0, "push": 0.2}, out=tmp_path / "c", record=rec)
    assert time.perf_counter() - start < 1.5
    r = fdem.replay(rec)
    assert len(r) > 1 and r.positions.shape[1:] == r.nodes.shape
    # the flag is reset: the next run goes to its end
    assert fdem.run(SLIDE, out=tmp_path / "d").end_state == "completed"


def test_check_reports_without_running(tmp_path):
    c = fdem.check(SLIDE, out=tmp_path / "k")
    assert "dt =" in c.report and "limited by" in c.report
    assert c.runs == [("run1", tmp_path / "k")] and (tmp_path / "k" / "mesh.png").is_file()
    assert not (tmp_path / "k" / "curve.csv").exists()


def test_api_is_the_cli_reference():
    # docs/dsl.md is `fdem api`'s output (a Rust test keeps the two in sync)
    assert fdem.api() == (ROOT / "docs" / "dsl.md").read_text()
    assert fdem.mm == 1e-3 and fdem.MPa == 1e6 and fdem.g_earth == 9.81


def test_help_reads_like_the_cli_reference():
    doc = fdem.run.__doc__
    for word in ("params", "out", "threads", "record", "max_steps", "progress", "ScriptError", "KeyboardInterrupt"):
        assert word in doc, word
