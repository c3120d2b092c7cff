"""fdem: combined finite-discrete element (FEM/DEM) simulation of masonry, from Python.

- ``fdem.run(script, params=...)`` runs a scene script and returns its :class:`Run`
  (curve columns as numpy arrays, the summary as a dict);
- ``fdem.check(script)`` builds its models without running them (``fdem check``);
- ``fdem.api()`` is the scene language's reference (``fdem api``);
- ``fdem.replay(path)`` opens an MCAP recording as numpy arrays (:class:`Recording`);
- ``fdem.study(path, client=...)`` runs a study file's cases on Dask (docs/python.md).

Everything is SI; the names of the curve's columns carry their units (``force_N``).
"""
from ._fdem import UNITS as _UNITS
from ._fdem import FdemError, ScriptError
from ._run import Check, Run, api, check, run
from ._replay import Frame, Recording, replay
from ._study import StudyResult, study

# the scene language's units as SI multipliers (``20 * fdem.mm``, ``fdem.MPa``, ``fdem.g_earth``)
globals().update(dict(_UNITS))

__all__ = [
    "Check",
    "FdemError",
    "Frame",
    "Recording",
    "Run",
    "ScriptError",
    "StudyResult",
    "api",
    "check",
    "replay",
    "run",
    "study",
] + [name for name, _ in _UNITS]
