"""froth: a fast, reproducible simulator of 2D liquid foams (the extended large-Q Potts model).

The engine is froth's Rust library; this package reads and drives it from Python:

* :class:`Config` — every key of ``froth config``, validated on every change;
* :class:`Simulation` — a foam in memory: its protocol (``substep``, ``cycle``, ``run``)
  exactly as ``froth run`` runs it, or by hand (``run_mcs``, ``slide_to``, ``measure``); the
  lattice and cells as numpy arrays; ``save`` / ``Simulation.load`` for run directories;
* :func:`run`, :func:`resume`, :func:`sweep` — what the CLI does, into run directories;
* :func:`open_run`, :func:`open_sweep` — run and sweep directories as pandas tables.
"""

from ._froth import (
    Config,
    ConfigSection,
    RunBusyError,
    Simulation,
    __version__,
)
from .runs import Run, Sweep, open_run, open_sweep, resume, run, sweep

__all__ = [
    "Config",
    "ConfigSection",
    "RunBusyError",
    "Simulation",
    "Run",
    "Sweep",
    "open_run",
    "open_sweep",
    "run",
    "resume",
    "sweep",
    "__version__",
]
