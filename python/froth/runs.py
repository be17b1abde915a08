"""Run and sweep directories: what ``froth run`` and ``froth sweep`` write, read back as
pandas tables, numpy arrays and dicts; and the calls that make them."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _froth
from ._froth import Config

PathLike = Union[str, "os.PathLike[str]"]

_SNAPSHOT = re.compile(r"^lattice_(\d+)\.npy$")


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - pandas is a dependency
        raise ImportError("reading run tables needs pandas: pip install pandas") from e
    return pandas


class Run:
    """A run directory (``froth run``'s ``--out``, ``froth.run``, ``Simulation.save``).

    Its files load on demand: ``config`` (a :class:`Config`), ``summary`` (a dict, None
    until the run is complete), ``meta``, ``timeseries`` / ``tracks`` / ``msd`` (pandas
    DataFrames), ``snapshots`` (the MCS of every lattice snapshot), ``lattice(mcs)`` (a numpy
    ``uint32`` array ``[y, x]``, or ``[z, y, x]`` for a 3D run) and ``cells(mcs)``; ``type_names``, ``cell_types`` (a typed
    run's ``cell_types.npy``) and ``types(mcs)`` (the type of every site).
    """

    def __init__(self, path: PathLike):
        self.path = Path(path)
        if not (self.path / "config.toml").is_file():
            raise ValueError(
                f"{self.path}: not a froth run directory (no config.toml); "
                "froth.run or `froth run --out DIR` makes one"
            )

    def __repr__(self) -> str:
        state = "complete" if self.complete else "not complete"
        return f"froth.Run({str(self.path)!r}, {state}, {len(self.snapshots)} snapshots)"

    def __fspath__(self) -> str:
        return str(self.path)

    @property
    def config(self) -> Config:
        """The run's resolved config."""
        return Config.load(self.path / "config.toml")

    @property
    def complete(self) -> bool:
        """Whether the run finished (its ``meta.json`` says so)."""
        meta = self.meta
        return bool(meta and meta.get("complete") is True)

    def _json(self, name: str) -> Optional[Dict[str, Any]]:
        p = self.path / name
        if not p.is_file():
            return None
        try:
            with open(p, encoding="utf-8") as f:
                value = json.load(f)
        except (ValueError, UnicodeDecodeError) as e:
            raise ValueError(f"{p}: not a JSON file froth wrote: {e}") from None
        if not isinstance(value, dict):
            raise ValueError(f"{p}: expected a JSON object, got {type(value).__name__}")
        return value

    @property
    def summary(self) -> Optional[Dict[str, Any]]:
        """``summary.json`` as a dict (τ fit, eccentricity, T1s, diffusion...); None until the
        run is complete."""
        return self._json("summary.json") if self.complete else None

    @property
    def meta(self) -> Optional[Dict[str, Any]]:
        """``meta.json``: version, seed, timings; None until the run is complete."""
        return self._json("meta.json")

    @property
    def timeseries(self):
        """``timeseries.csv`` as a pandas DataFrame, one row per measurement."""
        return _pandas().read_csv(self.path / "timeseries.csv")

    @property
    def tracks(self):
        """``tracks.csv`` (bubble centres per measurement) as a DataFrame; None without it."""
        p = self.path / "tracks.csv"
        return _pandas().read_csv(p) if p.is_file() else None

    @property
    def flow(self):
        """``flow.csv`` (a flow run's fields, one row per box: velocity, elastic strain, T1
        rate, each with its SE) as a DataFrame; None without ``[flow]``."""
        p = self.path / "flow.csv"
        return _pandas().read_csv(p) if p.is_file() else None

    @property
    def msd(self):
        """``msd.csv`` (the bubbles' mean squared displacement) as a DataFrame; None without it."""
        p = self.path / "msd.csv"
        return _pandas().read_csv(p) if p.is_file() else None

    @property
    def snapshots(self) -> List[int]:
        """The MCS of every lattice snapshot, in order."""
        d = self.path / "snapshots"
        if not d.is_dir():
            return []
        found = (_SNAPSHOT.match(name) for name in os.listdir(d))
        return sorted(int(m.group(1)) for m in found if m)

    def _at(self, mcs: Optional[int]) -> int:
        snaps = self.snapshots
        if not snaps:
            raise ValueError(f"{self.path}: the run has no snapshots")
        if mcs is None:
            return snaps[-1]
        if isinstance(mcs, bool) or not isinstance(mcs, (int, np.integer)):
            raise TypeError(f"mcs: must be an integer, got {type(mcs).__name__}")
        mcs = int(mcs)
        if mcs not in snaps:
            raise ValueError(
                f"{self.path}: no snapshot at MCS {mcs}; snapshots are at MCS {snaps}"
            )
        return mcs

    def lattice(self, mcs: Optional[int] = None) -> np.ndarray:
        """The lattice snapshot at ``mcs`` (default: the last) as a ``uint32`` array
        ``[y, x]``, y = 0 the bottom row, 0 the cavity or medium; for a 3D run (``dimensions``
        3) an array ``[z, y, x]`` of shape (D, H, W), x fastest in memory as froth stores it."""
        p = self.path / "snapshots" / f"lattice_{self._at(mcs)}.npy"
        try:
            # Never pickles: a snapshot is a plain integer array.
            lattice = np.load(p, allow_pickle=False)
        except (ValueError, EOFError, OSError) as e:
            raise ValueError(f"{p}: not a lattice snapshot froth wrote: {e}") from None
        if lattice.ndim not in (2, 3):
            raise ValueError(
                f"{self.path}: the snapshot at MCS {self._at(mcs)} has {lattice.ndim} dimensions; "
                "froth writes [y, x] (2D) or [z, y, x] (3D) arrays"
            )
        return lattice

    @property
    def dimensions(self) -> int:
        """2 for a 2D run, 3 for a 3D one (``foam.depth`` > 0): from ``summary.json`` once
        the run is complete, else from the first snapshot's array."""
        summary = self._json("summary.json")
        if summary and "dimensions" in summary:
            return int(summary["dimensions"])
        snaps = self.snapshots
        if snaps:
            p = self.path / "snapshots" / f"lattice_{snaps[0]}.npy"
            return int(np.load(p, mmap_mode="r").ndim)
        return 2

    @property
    def type_names(self) -> List[str]:
        """The names of the cell types by index, from the run's config: the medium, then
        ``types.cells`` in order (the study's bubbles and cavity: ``["cavity", "bubble"]``)."""
        return self.config.type_names

    @property
    def cell_types(self) -> Optional[np.ndarray]:
        """A typed run's ``cell_types.npy``: a ``uint8`` array whose entry ``id`` is the type
        index of cell ``id`` (entry 0, the medium, is 0; ``type_names[k]`` names type k). None
        for a run without ``[types]`` (its cells are the cavity, id 0, and bubbles)."""
        return _froth.cell_types_of(str(self.path))

    def types(self, mcs: Optional[int] = None) -> np.ndarray:
        """The type of every site of the snapshot at ``mcs`` (default: the last) as a ``uint8``
        array ``[y, x]`` (``[z, y, x]`` in 3D), laid out as :meth:`lattice`: 0 the medium, 1.. the declared types (a
        run without ``[types]``: 0 the cavity, 1 the bubbles)."""
        lattice = self.lattice(mcs)
        cell_types = self.cell_types
        if cell_types is None:
            return (lattice != 0).astype(np.uint8)
        top = int(lattice.max(initial=0))
        if top >= len(cell_types):
            raise ValueError(
                f"{self.path / 'cell_types.npy'}: has the types of cells 0..{len(cell_types)}, "
                f"but the snapshot at MCS {self._at(mcs)} holds cell {top}"
            )
        return cell_types[lattice]

    def cells(self, mcs: Optional[int] = None):
        """The cell table of the snapshot at ``mcs`` (default: the last) as a DataFrame."""
        return _pandas().read_csv(self.path / "snapshots" / f"cells_{self._at(mcs)}.csv")

    def foam_png(self, mcs: Optional[int] = None) -> Path:
        """The path of the foam picture of the snapshot at ``mcs`` (default: the last)."""
        return self.path / "snapshots" / f"foam_{self._at(mcs)}.png"

    @property
    def figures(self) -> Dict[str, Any]:
        """The figures ``froth plot`` draws for this run and ``froth view`` shows, with their
        data: ``{"figures": [{"name", "title", "kind", "panels": [{"title", "x_label",
        "y_label", "log_x", "log_y", "series": [{"label", "colour", "x", "y", "err"}]}]}],
        "colourings", "notes"}`` (docs/view.md, "The catalogue"); NaN is None."""
        return json.loads(_froth.catalogue_json(str(self.path)))

    def plot(self, out: Optional[PathLike] = None) -> List[Path]:
        """Draws the run's figures as ``froth plot`` does, into ``out`` (default
        ``<run>/plots``); returns the files written."""
        return [Path(p) for p in _froth.plot_dir(str(self.path), None if out is None else str(out))]

    def resume(self, progress: bool = False) -> "Run":
        """Continues the run from its checkpoint (see :func:`resume`)."""
        return resume(self.path, progress=progress)


class Sweep:
    """A sweep directory (``froth sweep``, :func:`sweep`): its runs and tables."""

    def __init__(self, path: PathLike):
        self.path = Path(path)
        if not (self.path / "runs").is_dir():
            raise ValueError(
                f"{self.path}: not a froth sweep directory (no runs/); "
                "froth.sweep or `froth sweep FILE --out DIR` makes one"
            )

    def __repr__(self) -> str:
        return f"froth.Sweep({str(self.path)!r}, {len(self.runs)} runs)"

    @property
    def runs(self) -> Dict[str, Run]:
        """The sweep's runs by name, in name order."""
        d = self.path / "runs"
        names = sorted(n for n in os.listdir(d) if (d / n / "config.toml").is_file())
        return {n: Run(d / n) for n in names}

    @property
    def table(self):
        """``sweep.csv``: one row per run, its grid values and results."""
        return _pandas().read_csv(self.path / "sweep.csv")

    @property
    def groups(self):
        """``groups.csv``: one row per grid point, means and standard errors over seeds."""
        return _pandas().read_csv(self.path / "groups.csv")

    @property
    def figures(self) -> Dict[str, Any]:
        """The sweep's figures (``groups``: each quantity of ``groups.csv`` against the first
        numeric grid key), as :attr:`Run.figures` has them."""
        return json.loads(_froth.catalogue_json(str(self.path)))

    def plot(self, out: Optional[PathLike] = None) -> List[Path]:
        """Draws the sweep's figures as ``froth plot SWEEP_DIR`` does, into ``out`` (default
        ``<sweep>/plots``); returns the files written."""
        return [Path(p) for p in _froth.plot_dir(str(self.path), None if out is None else str(out))]


def open_run(path: PathLike) -> Run:
    """The run directory at ``path``."""
    return Run(path)


def open_sweep(path: PathLike) -> Sweep:
    """The sweep directory at ``path``."""
    return Sweep(path)


def run(
    config: Union[Config, Dict[str, Any], PathLike, None] = None,
    out: Optional[PathLike] = None,
    seed: Optional[int] = None,
    progress: bool = False,
) -> Run:
    """Runs ``config`` (a :class:`Config`, a dict of keys, a TOML path, or None for the
    study's default) into the run directory ``out`` (default ``runs/<UTC time to the millisecond>-seed<seed>``, never shared by two runs),
    exactly as ``froth run`` does, and returns it. Ctrl-C stops the run at a checkpoint and
    raises KeyboardInterrupt; :func:`resume` continues it."""
    return Run(_froth.run_to_dir(config, out, seed, progress))


def resume(path: PathLike, progress: bool = False) -> Run:
    """Continues the stopped run in ``path`` from its checkpoint, as
    ``froth run --resume`` does; a complete run is returned as it is."""
    return Run(_froth.resume_dir(Path(path), progress))


def sweep(
    spec: PathLike,
    out: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    set: Optional[Dict[str, Any]] = None,
    progress: bool = False,
) -> Sweep:
    """Runs the sweep file ``spec`` into ``out`` (default ``sweeps/<file stem>``) on ``jobs``
    threads (default: every core), as ``froth sweep`` does; ``set`` overrides keys in every
    run. Complete runs are kept and stopped ones continued, so calling it again after Ctrl-C
    finishes the sweep."""
    return Sweep(_froth.sweep_to_dir(Path(spec), out, jobs, set, progress))
