"""A 3D run directory read back: lattices as [z, y, x] arrays, its cells table with z."""

import json

import numpy as np

import froth


def _three_d_run(tmp_path):
    """A hand-made 3D run directory: a 4 × 3 × 2 (W × H × D) lattice whose site (x, y, z)
    holds id 1 + x + 4y + 12z, as froth writes it (x fastest, shape (D, H, W))."""
    d = tmp_path / "run3"
    (d / "snapshots").mkdir(parents=True)
    (d / "config.toml").write_text("[foam]\nwidth = 4\nheight = 3\ndepth = 2\n")
    flat = np.arange(1, 25, dtype=np.uint32)
    np.save(d / "snapshots" / "lattice_0.npy", flat.reshape(2, 3, 4))
    rows = ["id,type,volume,surface,faces,x,y,z"] + [
        f"{i},1,1,6,6,{(i - 1) % 4},{(i - 1) // 4 % 3},{(i - 1) // 12}" for i in range(1, 25)
    ]
    (d / "snapshots" / "cells_0.csv").write_text("\n".join(rows) + "\n")
    return d


def test_a_3d_lattice_is_z_y_x(tmp_path):
    run = froth.open_run(_three_d_run(tmp_path))
    lat = run.lattice(0)
    assert lat.shape == (2, 3, 4) and lat.dtype == np.uint32
    for z in range(2):
        for y in range(3):
            for x in range(4):
                assert lat[z, y, x] == 1 + x + 4 * y + 12 * z
    assert run.dimensions == 3
    types = run.types(0)
    assert types.shape == (2, 3, 4) and types.sum() == 24
    cells = run.cells(0)
    assert list(cells.columns) == ["id", "type", "volume", "surface", "faces", "x", "y", "z"]
    row = cells[cells["id"] == 23].iloc[0]
    assert (row["x"], row["y"], row["z"]) == (2, 2, 1)
    assert lat[int(row["z"]), int(row["y"]), int(row["x"])] == 23


def test_dimensions_come_from_the_summary_when_complete(tmp_path):
    d = _three_d_run(tmp_path)
    (d / "summary.json").write_text(json.dumps({"dimensions": 3, "depth": 2}))
    assert froth.open_run(d).dimensions == 3
