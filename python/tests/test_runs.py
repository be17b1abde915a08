"""Runs and sweeps into directories, read back as tables."""

import numpy as np
import pytest

import froth
from conftest import SMALL, cli


def test_open_run_tables(tmp_path, small):
    r = froth.run(small, out=tmp_path / "r", seed=2)
    assert r.complete and r.summary["seed"] == 2 and r.meta["complete"] is True
    ts = r.timeseries
    assert list(ts["substep"]) == list(range(9)) and ts["mcs"].iloc[-1] == r.summary["mcs"]
    assert r.snapshots[0] == 0 and r.snapshots[-1] == r.summary["mcs"]
    lat = r.lattice(0)
    assert lat.dtype == np.uint32 and lat.shape == tuple(r.config.to_dict()[k] for k in ()) or lat.ndim == 2
    assert r.cells(0)["area"].sum() == lat.size
    assert r.tracks is not None and set(r.tracks["mcs"]) <= set(ts["mcs"])
    assert r.foam_png().is_file()
    with pytest.raises(ValueError, match="no snapshot at MCS 7"):
        r.lattice(7)
    assert r.config.seed == 2


def test_sweep_matches_the_cli(froth_bin, tmp_path):
    spec = tmp_path / "sweep.toml"
    sets = "\n".join(f'"{k}" = {v}' for k, v in SMALL.items())
    spec.write_text(f'replicates = 2\nseed = 4\n\n[set]\n{sets}\n\n[grid]\n"protocol.max_angle_deg" = [9.0, 18.0]\n')
    s = froth.sweep(spec, out=tmp_path / "py", jobs=2)
    assert len(s.runs) == 4 and all(r.complete for r in s.runs.values())
    assert len(s.table) == 4 and len(s.groups) == 2
    cli(froth_bin, "sweep", spec, "--out", tmp_path / "cli", "--jobs", "2")
    for name, run in s.runs.items():
        other = tmp_path / "cli" / "runs" / name / "timeseries.csv"
        assert (run.path / "timeseries.csv").read_bytes() == other.read_bytes(), name
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    with pytest.raises(ValueError, match=r"jobs: must be an integer in 1..=4096, got 0"):
        froth.sweep(spec, out=tmp_path / "x", jobs=0)
    with pytest.raises(ValueError, match=r"jobs: must be an integer in 1..=4096, got -2"):
        froth.sweep(spec, out=tmp_path / "x", jobs=-2)
    with pytest.raises(ValueError, match="key `protocol.max_angle_deg`"):
        froth.sweep(spec, out=tmp_path / "y", set={"protocol.max_angle_deg": 3.0})


def test_figures_are_the_catalogue_froth_plot_draws(froth_bin, tmp_path):
    r = froth.run(small_config(), out=tmp_path / "r", seed=3)
    cat = r.figures
    names = [f["name"] for f in cat["figures"]]
    assert names[0] == "timeseries" and "sides" in names
    first = cat["figures"][0]["panels"][0]
    assert first["title"] == "Cavity eccentricity" and first["x_is_mcs"] is True
    assert len(first["series"][0]["x"]) == len(r.timeseries)
    written = {p.stem for p in r.plot(tmp_path / "plots") if p.suffix == ".png"}
    assert written == set(names)
    cli(froth_bin, "plot", r.path, "--out", tmp_path / "cli")
    assert sorted(p.name for p in (tmp_path / "cli").iterdir()) == sorted(
        p.name for p in (tmp_path / "plots").iterdir()
    )
    with pytest.raises(ValueError, match="not a froth run directory"):
        froth._froth.catalogue_json(str(tmp_path))


def small_config():
    c = froth.Config()
    c.update(SMALL)
    return c


def test_damaged_run_files_raise_value_errors_naming_the_file(tmp_path, small):
    r = froth.run(small, out=tmp_path / "r", seed=2)
    meta = tmp_path / "r" / "meta.json"
    meta.write_text("[1]")
    with pytest.raises(ValueError, match=r"meta.json: expected a JSON object, got list"):
        r.complete
    meta.write_text("{ not json")
    with pytest.raises(ValueError, match=r"meta.json: not a JSON file froth wrote"):
        r.meta
    last = r.snapshots[-1]
    (tmp_path / "r" / "snapshots" / f"lattice_{last}.npy").write_bytes(b"garbage")
    with pytest.raises(ValueError, match=rf"lattice_{last}.npy: not a lattice snapshot froth wrote"):
        r.lattice()
    with pytest.raises(TypeError, match="mcs: must be an integer, got float"):
        r.lattice(800.0)
    assert r.lattice(np.int64(0)).shape == r.lattice(0).shape
