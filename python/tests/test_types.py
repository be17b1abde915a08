"""Cell types from Python (issue 23): declared and edited in a Config, read from a Simulation
as per-site and per-cell arrays, and from a run directory's cell_types.npy."""

import numpy as np
import pytest

import froth
from conftest import SMALL, cli

# Two types in the medium with the study's energies (every J 1, λ 1), so that the small foam
# starts as the study's does; every cell of the start is of the second type, B (index 2).
TYPES = {
    "types.cells": [{"name": "A"}, {"name": "B"}],
    "types.contact": [[0.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]],
    "types.start": "B",
}


@pytest.fixture
def typed():
    c = froth.Config()
    c.update({**SMALL, **TYPES})
    return c


def one_line(err):
    text = str(err.value)
    assert "\n" not in text and text, text
    return text


def test_types_are_config_keys(typed):
    plain = froth.Config()
    assert plain.type_names == ["cavity", "bubble"]
    assert plain["types.cells"] == [] and "types.contact" in plain
    assert typed.type_names == ["medium", "A", "B"]
    assert [typed.type_index(n) for n in typed.type_names] == [0, 1, 2]
    assert typed.types.start == "B" and typed["types.contact"][1] == [1.0, 1.0, 1.0]
    # A type's own keys, by its name, read and set as any key (an int for a float, as TOML allows).
    assert typed["types.cells.B.lambda_area"] == 1.0
    typed["types.cells.B.lambda_area"] = 2
    typed.types.contact = [[0.0, 3.0, 3.0], [3.0, 1.0, 1.0], [3.0, 1.0, 1.0]]
    assert typed["types.cells.B"]["lambda_area"] == 2.0 and typed["types.cells.A.lambda_area"] == 1.0
    assert 'name = "B"\n# λ·(A − target_area)²; without target_area, foam.bubble_area (or foam.targets\' per-cell rule).\nlambda_area = 2.0' in typed.to_toml()
    assert froth.Config.from_toml(typed.to_toml()) == typed
    assert froth.Config.from_dict(typed.to_dict()) == typed
    assert {"types.cells", "types.contact", "types.start", "types.medium"} <= set(typed.keys())
    # The study's config still writes no [types].
    assert "[types]" not in plain.to_toml()


def test_bad_types_raise_one_clear_line(froth_bin, typed, tmp_path):
    before = typed.copy()
    with pytest.raises(ValueError) as err:
        typed["types.cells.X.lambda_area"] = 2.0
    message = one_line(err)
    assert "`types.cells.X.lambda_area`" in message and "`A`, `B`" in message, message
    # The CLI says the same of `--set`.
    p = cli(froth_bin, "run", "--set", "types.cells.X.lambda_area=2.0", check=False)
    assert p.returncode == 2
    with pytest.raises(ValueError) as err:
        typed["types.contact"] = [[0.0, 1.0], [1.0, 0.0]]
    assert "3×3" in one_line(err)
    with pytest.raises(ValueError) as err:
        typed["types.start"] = "C"
    assert "types.start" in one_line(err)
    with pytest.raises(ValueError) as err:
        typed.type_index("C")
    assert one_line(err) == 'no cell type named "C"; the types are "medium", "A", "B"'
    with pytest.raises(KeyError, match="no such config key"):
        typed["types.cells.X.lambda_area"]
    assert typed == before, "a refused edit leaves the config as it was"


def test_a_simulation_gives_the_type_of_every_site_and_cell(typed):
    sim = froth.Simulation(typed, seed=4)
    lattice, types, cells = sim.lattice, sim.types(), sim.cell_types()
    assert types.dtype == np.uint8 and types.shape == lattice.shape
    assert cells.dtype == np.uint8 and len(cells) == lattice.max() + 1
    assert sim.type_names == ["medium", "A", "B"]
    # The medium is cell 0, type 0; every other cell of the start is of type B.
    assert cells[0] == 0 and (cells[1:] == 2).all()
    assert (types == cells[lattice]).all()
    assert ((types == 0) == (lattice == 0)).all() and (lattice == 0).sum() > 100
    # The study's preset: the cavity 0, the bubbles 1.
    plain = froth.Simulation(froth.Config.from_dict(SMALL), seed=4)
    assert ((plain.types() == 1) == (plain.lattice != 0)).all()
    assert plain.type_names == ["cavity", "bubble"]


def test_a_typed_run_keeps_its_cell_types(typed, tmp_path):
    run = froth.run(typed, out=tmp_path / "typed", seed=4)
    sim = froth.Simulation(typed, seed=4)
    stored = np.load(tmp_path / "typed" / "cell_types.npy")
    assert stored.dtype == np.uint8 and stored.ndim == 1
    assert (run.cell_types == stored).all() and (stored == sim.cell_types()).all()
    assert run.type_names == ["medium", "A", "B"]
    for mcs in run.snapshots:
        assert (run.types(mcs) == stored[run.lattice(mcs)]).all()
    assert ((run.types() == 0) == (run.lattice() == 0)).all()
    # A simulation saved by hand writes the same record.
    sim.save(tmp_path / "saved")
    assert (tmp_path / "saved" / "cell_types.npy").read_bytes() == (tmp_path / "typed" / "cell_types.npy").read_bytes()
    figures = run.figures
    assert [c["key"] for c in figures["colourings"]][0] == "type"
    assert figures["types"]["names"] == ["medium", "A", "B"] and figures["types"]["cells"] == stored.tolist()
    assert "cell_types" in [f["name"] for f in figures["figures"]]


def test_a_run_without_types_has_no_record(tmp_path):
    run = froth.run(froth.Config.from_dict(SMALL), out=tmp_path / "plain", seed=4)
    assert not (tmp_path / "plain" / "cell_types.npy").exists()
    assert run.cell_types is None and run.type_names == ["cavity", "bubble"]
    assert ((run.types() == 1) == (run.lattice() != 0)).all()
    assert run.figures["types"] is None


def test_a_bad_record_raises_one_clear_line(typed, tmp_path):
    run = froth.run(typed, out=tmp_path / "typed", seed=4)
    path = tmp_path / "typed" / "cell_types.npy"
    good = np.load(path)
    np.save(path, good.reshape(1, -1))
    with pytest.raises(ValueError) as err:
        run.cell_types
    assert "expected a 1-D array" in one_line(err) and "cell_types.npy" in str(err.value)
    np.save(path, np.where(good == 2, 3, good).astype(np.uint8))
    with pytest.raises(ValueError) as err:
        run.cell_types
    assert "has type 3" in one_line(err)
    np.save(path, good[:3])
    with pytest.raises(ValueError) as err:
        run.types()
    assert "has the types of cells 0..3" in one_line(err)


def test_a_typed_simulations_rows_hold_the_type_columns_of_its_timeseries(typed, tmp_path):
    sim = froth.Simulation(typed, seed=4)
    sim.run()
    rows = sim.rows
    # The type columns follow the rows' own, named as timeseries.csv names them.
    assert "boundary.medium.B" in rows and "sorting.B" in rows and "cells.B" in rows, sorted(rows)
    assert rows["cells.B"][0] == (sim.cell_types() == 2).sum()
    sim.save(tmp_path / "saved")
    header = (tmp_path / "saved" / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert list(rows) == header
