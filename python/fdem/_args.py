"""Checks and conversions of the arguments Python users pass: each error names its argument."""
from __future__ import annotations

import math
import numbers
import os
from pathlib import Path
from typing import Any, Mapping


def path_arg(name: str, value: Any, *, must_exist: bool = False) -> Path:
    """A str or os.PathLike as a Path; ``must_exist``: a missing file is FileNotFoundError."""
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name} must be a path (str or os.PathLike), not {type(value).__name__}")
    p = Path(value)
    if must_exist and not p.is_file():
        raise FileNotFoundError(f"{name}: no such file: {p}")
    return p


def optional_path(name: str, value: Any) -> Path | None:
    return None if value is None else path_arg(name, value)


def positive_int(name: str, value: Any, *, optional: bool = True) -> int | None:
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, not {type(value).__name__}")
    if value < 1:
        raise ValueError(f"{name} must be at least 1, not {value}")
    return int(value)


def rhai_text(name: str, value: Any) -> str:
    """A Python value as the text of a Rhai value, as ``fdem script --set`` takes it: numbers
    exactly (``repr``), bools, lists, and strings as they are (an expression such as
    ``"0.3*MPa"``, or else a bare word)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"{name} must be a finite number, not {v}")
        return repr(v)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(rhai_text(f"{name}[{i}]", v) for i, v in enumerate(value)) + "]"
    if hasattr(value, "tolist"):  # a numpy array or scalar
        return rhai_text(name, value.tolist())
    raise TypeError(
        f"{name} must be a number, bool, str or list of them, not {type(value).__name__}"
    )


def params_arg(value: Mapping[str, Any] | None) -> list[tuple[str, str]]:
    """``params={"push": 2e-3, "mesh": [8, 4]}`` as the ``(name, text)`` pairs of ``--set``."""
    if value is None:
        return []
    if not isinstance(value, Mapping):
        raise TypeError(f"params must be a dict of parameter values, not {type(value).__name__}")
    out = []
    for k, v in value.items():
        if not isinstance(k, str) or not k:
            raise TypeError(f"params: every key must be a parameter name (str), not {k!r}")
        out.append((k, rhai_text(f"params[{k!r}]", v)))
    return out
