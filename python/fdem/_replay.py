"""``replay``: an MCAP recording of a run as numpy arrays, to animate or analyse."""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from . import _fdem
from ._args import path_arg


@dataclass(frozen=True)
class Frame:
    """One recorded instant: ``positions`` (nodes × 2, m), ``damage`` (largest damage of each
    crack element, 0…1), ``broken`` (bool per crack element), ``stress`` (triangles × 3,
    ``[σx, σy, τxy]`` in each triangle's material frame, Pa; None if not recorded)."""

    step: int
    time: float
    positions: np.ndarray
    damage: np.ndarray
    broken: np.ndarray
    stress: np.ndarray | None


class Recording:
    """A recording read whole into memory.

    Topology (recorded once): ``nodes`` (reference positions, n × 2, m), ``triangles``
    (t × 3 node ids), ``triangle_block`` (block id of each triangle), ``blocks`` and
    ``block_tags`` (by block id), ``crack_elements`` (c × 4 node ids: one triangle's edge,
    then the other's), ``crack_between_blocks`` (True for mortar joints and contacts
    between units, False for crack elements inside a unit).

    Frames: ``len(rec)``, ``rec[k]`` or ``rec.frame(k)`` (a :class:`Frame`), and the same as
    arrays over all frames: ``steps``, ``times`` (s), ``positions`` (f × n × 2),
    ``damage`` and ``broken`` (f × c), ``stress`` (f × t × 3, or empty).

    Scalar histories: ``scalars`` maps every recorded scalar (the curve's columns and
    energies, named with their units) to an array over the recorded rows.
    """

    def __init__(self, d: dict):
        self.nodes: np.ndarray = d["nodes"]
        self.triangles: np.ndarray = d["triangles"]
        self.triangle_block: np.ndarray = d["triangle_block"]
        self.blocks: list[str] = list(d["blocks"])
        self.block_tags: list[str] = list(d["block_tags"])
        self.crack_elements: np.ndarray = d["crack_elements"]
        self.crack_between_blocks: np.ndarray = d["crack_between_blocks"]
        self.steps: np.ndarray = d["steps"]
        self.times: np.ndarray = d["times"]
        self.positions: np.ndarray = d["positions"]
        self.damage: np.ndarray = d["damage"]
        self.broken: np.ndarray = d["broken"]
        self.stress: np.ndarray = d["stress"]
        self.scalars: dict[str, np.ndarray] = dict(d["scalars"])

    def __len__(self) -> int:
        return len(self.steps)

    def frame(self, k: int) -> Frame:
        """Frame ``k`` (negative counts from the end)."""
        n = len(self)
        if not isinstance(k, (int, np.integer)) or isinstance(k, bool):
            raise TypeError(f"frame index must be an int, not {type(k).__name__}")
        if not -n <= k < n:
            raise IndexError(f"frame {k} out of range: the recording has {n} frames")
        return Frame(
            step=int(self.steps[k]),
            time=float(self.times[k]),
            positions=self.positions[k],
            damage=self.damage[k],
            broken=self.broken[k],
            stress=self.stress[k] if len(self.stress) else None,
        )

    __getitem__ = frame

    def displacement(self, k: int) -> np.ndarray:
        """Node displacements of frame ``k`` from the reference positions (n × 2, m)."""
        return self.frame(k).positions - self.nodes

    def __repr__(self) -> str:
        return (
            f"Recording({len(self.nodes)} nodes, {len(self.triangles)} triangles, "
            f"{len(self.blocks)} blocks, {len(self.crack_elements)} crack elements, {len(self)} frames)"
        )


def replay(path: str | os.PathLike) -> Recording:
    """Opens an MCAP recording (``fdem.run(..., record="run.mcap")`` or
    ``fdem script --record run.mcap``) as numpy arrays; see :class:`Recording`. A truncated
    or foreign file raises :class:`fdem.FdemError` naming it."""
    p = path_arg("path", path, must_exist=True)
    return Recording(_fdem.replay(str(p)))
