"""``run``, ``check`` and ``api``: one scene script, as ``fdem script`` / ``fdem check`` run it."""
from __future__ import annotations

import difflib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from . import _fdem
from ._args import optional_path, params_arg, path_arg, positive_int
from ._progress import run_progress


@dataclass(frozen=True)
class Run:
    """One analysis (``s.run(...)``) of a script, read back from its folder.

    ``columns`` maps the curve's column names, which carry their units (``force_N``,
    ``displacement_m``, ``kinetic_J``), to numpy arrays over the curve's rows; ``run[name]``
    is the same. ``summary`` is summary.json as a dict. ``end_state`` is ``completed``,
    ``stopped`` (an end condition or ``max_steps``), ``unstable`` (``reason`` says why),
    ``interrupted`` or ``error``.
    """

    name: str
    path: Path
    end_state: str
    reason: str
    columns: dict[str, np.ndarray]
    summary: dict[str, Any]
    warnings: list[str]
    _peaks: dict[str, float] = field(repr=False)

    @classmethod
    def _from(cls, d: dict) -> "Run":
        return cls(
            name=d["name"],
            path=Path(d["path"]),
            end_state=d["end_state"],
            reason=d["reason"],
            columns=dict(d["columns"]),
            summary=json.loads(d["summary"]) if d["summary"] else {},
            warnings=list(d["warnings"]),
            _peaks=dict(d["peaks"]),
        )

    def _known(self, name: str) -> None:
        if name not in self.columns:
            near = difflib.get_close_matches(name, self.columns, n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise KeyError(f"run `{self.name}` has no column `{name}`{hint} (columns: {', '.join(self.columns)})")

    def __getitem__(self, name: str) -> np.ndarray:
        self._known(name)
        return self.columns[name]

    def __repr__(self) -> str:
        rows = len(next(iter(self.columns.values()), []))
        return (
            f"Run({self.name!r}, {self.end_state}, {rows} rows of {len(self.columns)} columns, "
            f"{len(self.warnings)} warnings, path={str(self.path)!r})"
        )

    def peak(self, name: str) -> float:
        """The value of largest magnitude of a curve column, with its sign (NaN for no rows)."""
        self._known(name)
        return self._peaks[name]


@dataclass(frozen=True)
class Check:
    """What ``fdem check`` reports of a script's models: ``report`` (its text) and, per run,
    ``(name, folder)`` whose ``mesh.png`` shows the mesh."""

    report: str
    runs: list[tuple[str, Path]]

    def __str__(self) -> str:
        return self.report


def run(
    script: str | os.PathLike,
    params: Mapping[str, Any] | None = None,
    out: str | os.PathLike | None = None,
    threads: int | None = None,
    record: str | os.PathLike | None = None,
    max_steps: int | None = None,
    progress: bool | Callable[[int, float, int], Any] | None = None,
) -> "Run | list[Run]":
    """Runs a scene script, as ``fdem script SCRIPT [--set k=v] [--out OUT] [--threads N]``.

    - ``params``: values for the script's ``param(name, default)`` calls. Numbers, bools
      and lists are passed exactly; a str is a Rhai expression (``"0.3*MPa"``) or else a
      bare word (``"linear"``). A name the script never reads before its first run is an
      error before anything runs.
    - ``out``: the folder of the first run (later runs get sub-folders); default
      ``out/<script stem>`` under the working directory.
    - ``threads``: threads of the run (default: all cores); results are bit-identical for
      any number.
    - ``record``: an ``.mcap`` file to record every frame to (``fdem.replay`` reads it).
    - ``max_steps``: stops every run after that many steps.
    - ``progress``: ``True`` for a progress bar (tqdm if installed), or a callable
      ``(run, fraction, step)`` called about every 50 ms. Nothing prints otherwise: warnings
      are in ``Run.warnings``, the script's prints in ``print.txt`` in its folder.

    Returns the script's :class:`Run`, or a list of them if it ran several. Raises
    :class:`fdem.ScriptError` (with ``file``, ``line``, ``col``) for an error in the script,
    :class:`fdem.FdemError` for a model that cannot be built, ``KeyboardInterrupt`` on
    Ctrl-C (within a second; what the run wrote, the recording too, stays valid). A run
    that went unstable is no exception: its ``end_state`` is ``unstable``.
    """
    path = path_arg("script", script, must_exist=True)
    pairs = params_arg(params)
    out_p = optional_path("out", out)
    threads = positive_int("threads", threads)
    rec = optional_path("record", record)
    if rec is not None and rec.suffix != ".mcap":
        raise ValueError(f"record must be an .mcap file, not {rec}")
    max_steps = positive_int("max_steps", max_steps)
    callback, bar = run_progress(progress, path.stem)
    try:
        runs = _fdem.run(
            str(path),
            pairs,
            None if out_p is None else str(out_p),
            threads,
            None if rec is None else str(rec),
            max_steps,
            callback,
        )
    finally:
        if bar is not None:
            bar.close()
    runs = [Run._from(d) for d in runs]
    if not runs:
        raise _fdem.FdemError(f"{path}: the script ran no analysis (no s.run(...))")
    return runs[0] if len(runs) == 1 else runs


def check(
    script: str | os.PathLike,
    params: Mapping[str, Any] | None = None,
    out: str | os.PathLike | None = None,
) -> Check:
    """Builds a script's models and reports them without running, as ``fdem check``:
    counts, Δt and what limits it, an estimate of the run time, and ``mesh.png`` in each
    run's folder (default ``out/<script stem>``)."""
    path = path_arg("script", script, must_exist=True)
    pairs = params_arg(params)
    out_p = optional_path("out", out) or Path("out") / path.stem
    runs, report = _fdem.check(str(path), pairs, str(out_p))
    return Check(report=report, runs=[(n, Path(p)) for n, p in runs])


def api() -> str:
    """The scene language's reference (Markdown), as ``fdem api`` prints it."""
    return _fdem.api()
