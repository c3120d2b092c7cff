"""``study``: a study file's cases on Dask distributed; its declarations and reduction in fdem.

fdem evaluates the study file where ``study`` is called: it declares the cases (grids,
samples, bisection rounds), hands the ones not yet finished to Dask, and once they are
back writes ``results.csv`` and calls the file's ``reduce(r)``, exactly as ``fdem study``
does. Each case runs on a worker as ``fdem study`` runs it, into its own folder
``OUT/cases/<id>`` that ends with a ``case.json`` marker.

Files come back in one of two ways (``files=``):

- ``"shared"`` (default): the workers write the case folders straight into ``OUT``,
  which must be the same path on every worker (a LocalCluster, a cluster's shared
  filesystem). Submitted cases run to the end even when the client goes away; a later
  ``study`` call with the same file and ``OUT`` collects them.
- ``"archive"``: the workers run each case in a temporary folder and return it as a
  .tar.gz, which the client unpacks into ``OUT/cases/<id>``; the scene script and the
  ``.rhai`` files beside it travel with the task. Cases finished while no client was
  connected are run again.
"""
from __future__ import annotations

import asyncio
import concurrent.futures
import hashlib
import io
import os
import shutil
import tarfile
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from . import _fdem
from ._args import optional_path, params_arg, path_arg, positive_int
from ._progress import Bar


@dataclass(frozen=True)
class StudyResult:
    """What a study left in ``out``: ``cases`` (per case its ``id``, ``params`` as the
    ``--set`` texts, ``state``: completed / stopped / unstable / error, ``message``,
    ``dir``), ``brackets`` (per bisected parameter ``(fails, holds)``), ``csv``
    (results.csv) and whatever the file's ``reduce(r)`` wrote."""

    out: Path
    cases: list[dict[str, Any]]
    brackets: dict[str, tuple[float, float]]

    def __repr__(self) -> str:
        states = [c["state"] for c in self.cases]
        counts = ", ".join(f"{states.count(k)} {k}" for k in sorted(set(states)))
        return f"StudyResult({len(self.cases)} cases: {counts}; out={str(self.out)!r})"

    @property
    def csv(self) -> Path:
        return self.out / "results.csv"

    def table(self) -> dict[str, np.ndarray]:
        """results.csv by column: numbers as float arrays, the rest as arrays of str."""
        import csv

        with open(self.csv, newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        out: dict[str, np.ndarray] = {}
        for i, h in enumerate(header):
            col = [r[i] for r in body]
            try:
                out[h] = np.array([float(v) if v else np.nan for v in col])
            except ValueError:
                out[h] = np.array(col, dtype=str)
        return out


def _key(case: dict) -> str:
    """The case's Dask key: the same for every client of the same study folder, so that a
    reconnecting client attaches to a case still running instead of running it twice."""
    where = hashlib.sha1(os.path.abspath(case["dir"]).encode()).hexdigest()[:12]
    return f"fdem-case-{case['id']}-{where}"


def _sources(scene: str) -> dict[str, str]:
    """The scene and the .rhai files beside it (the modules it may import), by name."""
    d = Path(scene).parent
    return {p.name: p.read_text() for p in sorted(d.glob("*.rhai"))}


def _task(scene: str, params: list, dir: str, threads: int, files: str, sources: dict | None):
    """One case on a worker: ``(state, message, archive or None)``."""
    if files == "shared":
        # a case already finished in its folder is not run again: Dask reruns a task whose
        # result died with its worker, and the folder is the result
        state, message = _fdem.run_case(scene, params, dir, threads, True)
        return state, message, None
    with tempfile.TemporaryDirectory(prefix="fdem-case-") as tmp:
        here = Path(tmp) / "scene"
        here.mkdir()
        for name, text in (sources or {}).items():
            (here / name).write_text(text)
        case = Path(tmp) / "case"
        state, message = _fdem.run_case(str(here / Path(scene).name), params, str(case), threads)
        buf = io.BytesIO()
        with tarfile.open(fileobj=buf, mode="w:gz") as t:
            t.add(case, arcname=".")
        return state, message, buf.getvalue()


def _unpack(archive: bytes, dir: str) -> None:
    d = Path(dir)
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    with tarfile.open(fileobj=io.BytesIO(archive), mode="r:gz") as t:
        try:
            t.extractall(d, filter="data")
        except TypeError:  # Python without tarfile filters
            t.extractall(d)


class _DaskExecutor:
    """The callable fdem hands the cases to: submits them, waits, unpacks archives, and
    returns ``{id: message}`` for the cases whose task raised."""

    def __init__(self, client, threads: int, files: str, retries: int, bar: Bar | None):
        self.client, self.threads, self.files, self.retries, self.bar = client, threads, files, retries, bar
        self.done = 0

    def __call__(self, cases: list[dict]) -> dict[str, str]:
        from distributed import as_completed, fire_and_forget

        if self.bar is not None:
            self.bar.grow(len(cases))
        futures = {}
        for c in cases:
            sources = _sources(c["scene"]) if self.files == "archive" else None
            f = self.client.submit(
                _task,
                c["scene"],
                c["params"],
                c["dir"],
                self.threads,
                self.files,
                sources,
                key=_key(c),
                pure=False,
                retries=self.retries,
            )
            if self.files == "shared":
                fire_and_forget(f)  # runs to the end even if this client goes away
            futures[f] = c
        failures: dict[str, str] = {}
        try:
            for f in as_completed(list(futures)):
                c = futures[f]
                try:
                    _, _, archive = f.result()
                except (Exception, asyncio.CancelledError, concurrent.futures.CancelledError) as e:
                    # the task raised, its workers kept dying, or someone cancelled it
                    failures[c["id"]] = f"{type(e).__name__}: {e}"
                else:
                    if archive is not None:
                        _unpack(archive, c["dir"])
                f.release()  # the result is in its folder: nothing for Dask to keep or recompute
                self.done += 1
                if self.bar is not None:
                    self.bar.update(self.done, c["id"])
        except KeyboardInterrupt:
            self.client.cancel(list(futures), force=True)
            raise
        return failures


def study(
    path: str | os.PathLike,
    client: Any = None,
    params: Mapping[str, Any] | None = None,
    out: str | os.PathLike | None = None,
    threads_per_case: int = 1,
    reuse: bool = True,
    files: str = "shared",
    retries: int = 1,
    progress: bool = False,
    yes: bool = False,
    pages: str | os.PathLike | None = None,
) -> StudyResult:
    """Runs a study file (``fdem study``; docs/studies.md) with its cases on Dask.

    - ``client``: a ``distributed.Client`` (of a ``Client("tcp://host:8786")``, a
      dask-jobqueue ``SLURMCluster``, …); ``None`` starts a ``LocalCluster`` of one
      single-threaded worker process per core for the call; ``"serial"`` runs the cases
      one after the other in this process, as ``fdem study --jobs 1``.
    - ``params``: the study file's ``param(name, default)`` values (``--set``).
    - ``out``: the study's folder (default ``out/<study stem>``).
    - ``threads_per_case``: threads of each case's run (results do not depend on it).
    - ``reuse``: cases whose folder already holds a finished run with the same parameters
      are read back, not submitted again (an interrupted study resumes). ``False`` runs
      every case again.
    - ``files``: ``"shared"`` or ``"archive"``: how the case folders come back (see the
      module's doc).
    - ``retries``: Dask retries of a case whose task raised (a case that fails in fdem,
      unstable or with a script error, does not raise: it is a row of results.csv).
      A case whose worker dies is rescheduled by Dask without using them, up to the
      ``distributed.scheduler.allowed-failures`` setting.
    - ``progress``: a bar that counts cases.
    - ``yes``: allow more than 10,000 cases.
    - ``pages``: where the reduction's pages and charts go (``--pages``; default ``out``).

    Raises :class:`fdem.ScriptError` for an error in the study file or a case's scene that
    shows when its first case is built (before any case runs), ``KeyboardInterrupt`` on
    Ctrl-C (the cases submitted are cancelled; those finished are kept).
    """
    p = path_arg("path", path, must_exist=True)
    pairs = params_arg(params)
    out_p = optional_path("out", out) or Path("out") / p.stem
    threads = positive_int("threads_per_case", threads_per_case, optional=False)
    if files not in ("shared", "archive"):
        raise ValueError(f'files must be "shared" or "archive", not {files!r}')
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries must be an int ≥ 0, not {retries!r}")
    pages_p = optional_path("pages", pages)
    bar = Bar(0, "cases", p.stem) if progress else None

    def run(executor):
        return _fdem.study(
            str(p), str(out_p), pairs, executor, 1, reuse, yes, None if pages_p is None else str(pages_p)
        )

    def on_dask(c):
        return run(_DaskExecutor(c, threads, files, retries, bar))

    try:
        if isinstance(client, str):
            if client != "serial":
                raise ValueError(f'client must be a distributed.Client, None or "serial", not {client!r}')
            d = run(None)
        elif client is None:
            try:
                from distributed import Client, LocalCluster
            except ImportError as e:
                raise ImportError(
                    'fdem.study runs its cases on Dask: pip install "dask[distributed]" '
                    '(the package\'s extra "dask"), or pass client="serial"'
                ) from e

            with LocalCluster(
                n_workers=os.cpu_count() or 1,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
            ) as cluster, Client(cluster) as c:
                d = on_dask(c)
        else:
            if not hasattr(client, "submit"):
                raise TypeError(f"client must be a distributed.Client, not {type(client).__name__}")
            d = on_dask(client)
    finally:
        if bar is not None:
            bar.close()
    return StudyResult(
        out=Path(d["out"]),
        cases=[dict(c) for c in d["cases"]],
        brackets={name: (fails, holds) for name, fails, holds in d["brackets"]},
    )
