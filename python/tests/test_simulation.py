"""The in-memory simulation: identity with the CLI, exact bookkeeping, safe arrays, saved
runs the CLI understands, and bad arguments."""

import gc
import json
import math
import shutil

import numpy as np
import pytest

import froth
from conftest import cli, write_config

SAME = ["config.toml", "timeseries.csv", "tracks.csv", "msd.csv", "summary.json", "foam.csv"]


def assert_same_run(a, b, files=SAME):
    for name in files:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    sa = sorted(p.name for p in (a / "snapshots").iterdir())
    sb = sorted(p.name for p in (b / "snapshots").iterdir())
    assert sa == sb
    for name in sa:
        assert (a / "snapshots" / name).read_bytes() == (b / "snapshots" / name).read_bytes(), name


def test_protocol_is_byte_identical_to_froth_run(froth_bin, tmp_path, small):
    cli(froth_bin, "run", write_config(tmp_path / "c.toml", small), "--seed", 5, "--out", tmp_path / "cli")
    sim = froth.Simulation(small, seed=5)
    summary = sim.run()
    assert sim.finished and sim.mcs == json.loads((tmp_path / "cli" / "summary.json").read_text())["mcs"]
    sim.save(tmp_path / "py")
    assert_same_run(tmp_path / "cli", tmp_path / "py")
    last = froth.open_run(tmp_path / "cli").lattice()
    assert sim.lattice.dtype == np.uint32 and np.array_equal(sim.lattice, last)
    assert summary["eccentricity_final"] == froth.open_run(tmp_path / "cli").summary["eccentricity_final"]
    # froth.run writes the same directory as the CLI.
    r = froth.run(small, out=tmp_path / "run", seed=5)
    assert r.complete
    assert_same_run(tmp_path / "cli", r.path)


def test_substeps_and_cycles_are_the_protocol(tmp_path, small):
    whole = froth.Simulation(small, seed=2)
    whole.run()
    stepped = froth.Simulation(small, seed=2)
    first = stepped.substep()
    assert first["substep"] == 1 and first["phase"] == "cold"
    last = stepped.cycle()
    assert last["substep"] == 4 and stepped.progress == (4, 8)
    while stepped.substep() is not None:
        pass
    assert stepped.finished and stepped.substep() is None and stepped.cycle() is None
    whole.save(tmp_path / "a")
    stepped.save(tmp_path / "b")
    assert_same_run(tmp_path / "a", tmp_path / "b")


def test_run_mcs_is_additive_and_exact(small):
    a = froth.Simulation(small, seed=4)
    b = froth.Simulation(small, seed=4)
    a.run_mcs(30, temperature=0.5)
    b.run_mcs(10, temperature=0.5)
    b.run_mcs(0, temperature=0.5)
    b.run_mcs(20, temperature=0.5)
    assert a.mcs == b.mcs == 30
    assert np.array_equal(a.lattice, b.lattice)
    assert a.energy == b.energy and a.attempts == b.attempts == 30 * a.lattice.size
    assert 0 < a.acceptance < 1


def test_cells_and_cavity_match_the_lattice(small):
    sim = froth.Simulation(small, seed=1)
    sim.run_mcs(20, 0.5)
    lat = sim.lattice
    cells = sim.cells
    counts = np.bincount(lat.ravel())
    assert np.array_equal(cells["area"], counts[cells["id"]])
    assert cells["area"].sum() == lat.size
    assert cells["type"][cells["id"] == 0][0] == 0 and set(cells["type"][cells["id"] > 0]) == {1}
    assert sim.cavity["area"] == counts[0]
    row = sim.measure()
    assert row["phase"] == "manual" and row["mcs"] == 20 and row["temperature"] == 0.5
    assert row["cavity_area"] == counts[0]
    assert math.isclose(row["eccentricity"], sim.cavity["eccentricity"], rel_tol=1e-12)
    assert sim.rows["mcs"][-1] == 20 and list(sim.timeseries.columns) == list(sim.rows)


def test_slides_rotate_rows_and_keep_areas(small):
    sim = froth.Simulation(small, seed=1)
    before = sim.lattice
    areas = dict(zip(sim.cells["id"], sim.cells["area"]))
    sim.slide_to(20.0)
    assert math.isclose(sim.angle_deg, 20.0) and math.isclose(sim.strain, math.tan(math.radians(20)))
    after = sim.lattice
    for y in range(before.shape[0]):
        assert any(np.array_equal(np.roll(before[y], s), after[y]) for s in range(before.shape[1])), y
    assert dict(zip(sim.cells["id"], sim.cells["area"])) == areas
    sim.slide_by(-20.0)
    assert np.array_equal(sim.lattice, before) and sim.strain == 0.0
    sim.shear_to(2.5)
    assert sim.strain == 2.5


def test_lattice_arrays_are_owned_copies(small):
    sim = froth.Simulation(small, seed=3)
    lat = sim.lattice
    kept = lat.copy()
    sim.run_mcs(40, 1.0)
    assert np.array_equal(lat, kept), "the array does not follow the engine"
    assert not np.array_equal(sim.lattice, kept)
    lat[:] = 0
    assert sim.lattice.any(), "writing the array does not write the engine"
    late = sim.lattice
    del sim
    gc.collect()
    assert late.sum() > 0 and late.flags.owndata or late.base is not None


def test_save_then_froth_fit(froth_bin, tmp_path, small):
    c = small.copy()
    c["protocol.cycles"] = 6
    sim = froth.Simulation(c, seed=1)
    sim.run()
    sim.save(tmp_path / "run")
    p = cli(froth_bin, "fit", tmp_path / "run")
    assert "τ" in p.stdout or "tau" in p.stdout.lower()
    refit = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert refit["eccentricity_final"] == sim.summary["eccentricity_final"]


def test_checkpoint_round_trip(froth_bin, tmp_path, small):
    cli(froth_bin, "run", write_config(tmp_path / "c.toml", small), "--seed", 8, "--out", tmp_path / "cli")
    sim = froth.Simulation(small, seed=8)
    sim.substep()
    sim.substep()
    sim.substep()
    sim.save(tmp_path / "mid")
    assert (tmp_path / "mid" / "checkpoint.bin").is_file()
    assert not froth.open_run(tmp_path / "mid").complete
    shutil.copytree(tmp_path / "mid", tmp_path / "mid_cli")
    loaded = froth.Simulation.load(tmp_path / "mid")
    assert loaded.mcs == sim.mcs and loaded.progress == sim.progress
    assert np.array_equal(loaded.lattice, sim.lattice) and loaded.energy == sim.energy
    loaded.run()
    loaded.save(tmp_path / "after")
    files = ["timeseries.csv", "tracks.csv", "summary.json"]
    for name in files:
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "after" / name).read_bytes(), name
    # The CLI continues a directory Python saved, to the same run.
    cli(froth_bin, "run", "--resume", tmp_path / "mid_cli")
    for name in files:
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "mid_cli" / name).read_bytes(), name
    last = froth.open_run(tmp_path / "cli").snapshots[-1]
    assert np.array_equal(froth.open_run(tmp_path / "mid_cli").lattice(last), froth.open_run(tmp_path / "cli").lattice(last))


def test_bad_arguments(tmp_path, small):
    sim = froth.Simulation(small, seed=1)
    with pytest.raises(ValueError, match=r"n: must be an integer in 0..=18446744073709551615, got -1"):
        sim.run_mcs(-1)
    with pytest.raises(ValueError, match=r"n: must be an integer in 0..=\d+, got 1180591620717411303424"):
        sim.run_mcs(2**70)
    with pytest.raises(ValueError, match=r"seed: must be an integer in 0..=18446744073709551615, got -1"):
        froth.Simulation(small, seed=-1)
    with pytest.raises(TypeError, match="seed: must be an integer, got str"):
        froth.Simulation(small, seed="7")
    with pytest.raises(ValueError, match=r"seed: must be an integer in 0"):
        froth.run(small, out=tmp_path / "never", seed=2**64)
    assert not (tmp_path / "never").exists()
    with pytest.raises(ValueError, match=r"scale: must be an integer in 1..=32, got -1"):
        sim.foam_png(scale=-1)
    with pytest.raises(ValueError, match=r"temperature: must be a finite number ≥ 0, got -0.5"):
        sim.run_mcs(1, temperature=-0.5)
    with pytest.raises(ValueError, match="temperature"):
        sim.run_mcs(1, temperature=float("nan"))
    with pytest.raises(ValueError, match="angle_deg: must be an angle strictly between -45 and 45 degrees, got 95"):
        sim.slide_to(95)
    with pytest.raises(ValueError, match="strain: must be a finite number"):
        sim.shear_to(float("inf"))
    with pytest.raises(TypeError):
        sim.run_mcs("ten")
    assert sim.mcs == 0, "refused calls change nothing"
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match="holds files already"):
        sim.save(tmp_path / "full")
    assert sorted(p.name for p in (tmp_path / "full").iterdir()) == ["notes.txt"]
    assert not list(tmp_path.glob(".*partial*"))
    with pytest.raises(ValueError, match="not a run directory|config.toml"):
        froth.Simulation.load(tmp_path / "full")
    stages = froth.Simulation(froth.Config("stages"))
    with pytest.raises(ValueError, match=r"only \"cycles\" has shear cycles"):
        stages.cycle()
    sim.run()
    sim.save(tmp_path / "done")
    with pytest.raises(ValueError, match="the run is complete"):
        froth.Simulation.load(tmp_path / "done")
    with pytest.raises(ValueError, match="not a froth run directory"):
        froth.open_run(tmp_path / "full")


def test_progress_bar_only_when_asked(small, capfd):
    sim = froth.Simulation(small, seed=1)
    sim.run_mcs(20)
    assert capfd.readouterr().err == ""
    sim.run_mcs(20, progress=True)
    assert "20/20" in capfd.readouterr().err


def test_foam_picture(small):
    sim = froth.Simulation(small, seed=1)
    png = sim.foam_png(scale=3)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    height, width = sim.shape
    # The PNG header holds the image's width and height, 3 pixels a site.
    assert int.from_bytes(png[16:20], "big") == 3 * width and int.from_bytes(png[20:24], "big") == 3 * height
    assert sim._repr_png_()[:8] == png[:8]
    with pytest.raises(ValueError, match=r"scale: must be an integer in 1..=32, got 0"):
        sim.foam_png(scale=0)


def test_a_copy_branches_the_trajectory(tmp_path, small):
    import copy

    a = froth.Simulation(small, seed=5)
    a.substep()
    a.run_mcs(7, temperature=0.5)
    strain = a.strain
    b = a.copy()
    c = copy.deepcopy(a)
    b.slide_to(15.0)
    b.run_mcs(20, temperature=1.0)
    assert a.mcs + 20 == b.mcs and a.strain == strain != b.strain, "the copy is independent"
    assert not np.array_equal(a.lattice, b.lattice)
    a.run()
    c.run()
    a.save(tmp_path / "a")
    c.save(tmp_path / "c")
    assert_same_run(tmp_path / "a", tmp_path / "c")


def test_numpy_integers_and_huge_pictures_get_the_usual_messages(small):
    sim = froth.Simulation(small, seed=np.uint16(4))
    # numpy integers are judged by their value, as Python's are.
    with pytest.raises(ValueError, match=r"n: must be an integer in 0..=18446744073709551615, got -2"):
        sim.run_mcs(np.int64(-2))
    sim.run_mcs(np.int64(2))
    assert sim.mcs == 2
    with pytest.raises(TypeError, match="n: must be an integer, got float"):
        sim.run_mcs(2.0)
    # A picture over 16384 × 16384 pixels is refused before it is drawn.
    big = small.copy()
    big.update({"foam.bubbles_x": 60, "foam.bubbles_y": 60, "foam.bubble_area": 80,
                "cavity.area_ratio": 0.0, "output.png_scale": 1})
    sim = froth.Simulation(big)
    with pytest.raises(ValueError, match=r"scale: 32 pixels a site make a 577×499 lattice a 18464×15968 picture, above the 268435456 pixels allowed"):
        sim.foam_png(32)
    assert sim.foam_png(16)[:4] == b"\x89PNG"
