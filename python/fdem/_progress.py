"""Progress for long calls: a tqdm bar if tqdm is installed, else one line on stderr."""
from __future__ import annotations

import sys
from typing import Any, Callable


class Bar:
    """A bar of ``total`` units (``update(done)`` sets the position); closed with ``close()``."""

    def __init__(self, total: float, unit: str, desc: str):
        self.total, self.unit, self.desc = total, unit, desc
        try:
            from tqdm.auto import tqdm
        except ImportError:
            self._tqdm = None
        else:
            self._tqdm = tqdm(total=total, unit=unit, desc=desc, dynamic_ncols=True)

    def grow(self, n: float) -> None:
        """``n`` more units to do."""
        self.total += n
        if self._tqdm is not None:
            self._tqdm.total = self.total
            self._tqdm.refresh()

    def update(self, done: float, note: str = "") -> None:
        if self._tqdm is not None:
            self._tqdm.n = done
            if note:
                self._tqdm.set_postfix_str(note, refresh=False)
            self._tqdm.refresh()
        else:
            sys.stderr.write(f"\r{self.desc}: {done:.0f}/{self.total:.0f} {self.unit} {note}  ")
            sys.stderr.flush()

    def close(self) -> None:
        if self._tqdm is not None:
            self._tqdm.close()
        else:
            sys.stderr.write("\n")


def run_progress(progress: Any, desc: str) -> tuple[Callable | None, Bar | None]:
    """The callback ``(run, fraction, step)`` for ``progress``: None/False, True (a bar), or
    the user's own callable."""
    if progress is None or progress is False:
        return None, None
    if progress is True:
        bar = Bar(100, "%", desc)
        return (lambda run, fraction, step: bar.update(100 * fraction, f"run {run}, step {step}")), bar
    if callable(progress):
        return progress, None
    raise TypeError(
        f"progress must be True, False or a callable(run, fraction, step), not {type(progress).__name__}"
    )
