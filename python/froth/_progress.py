"""The progress bar the engine draws when a call is given ``progress=True``: tqdm's (which
renders in Jupyter too) when it is installed, else one line of text on stderr."""

import sys
import time


class _TextBar:
    def __init__(self, total, unit):
        self.total, self.unit, self.done = total, unit, 0
        self.start = time.monotonic()
        self._last = 0.0

    def update_to(self, done):
        self.done = done
        now = time.monotonic()
        if now - self._last >= 0.2 or done >= self.total:
            self._last = now
            width = 30
            filled = int(width * done / self.total) if self.total else width
            rate = done / max(now - self.start, 1e-9)
            sys.stderr.write(
                f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{self.total} {self.unit}"
                f" ({rate:.1f}/s)"
            )
            sys.stderr.flush()

    def close(self):
        sys.stderr.write("\n")
        sys.stderr.flush()


class _TqdmBar:
    def __init__(self, tqdm, total, unit):
        self.bar = tqdm(total=total, unit=f" {unit}", leave=True)

    def update_to(self, done):
        self.bar.update(done - self.bar.n)

    def close(self):
        self.bar.close()


def bar(total, unit):
    """A bar over ``total`` units, told the number done with ``update_to`` and ended by
    ``close``."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _TextBar(total, unit)
    return _TqdmBar(tqdm, total, unit)
