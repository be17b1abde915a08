"""A 3D run directory read back: lattices as [z, y, x] arrays, its cells table with z."""

import numpy as np

import froth
from conftest import cli

# A small 3D coarsening run: 48 Voronoi bubbles on 16 × 12 × 10 (W × H × D) periodic sites.
CONFIG = """seed = 3
[model]
boundary_y = "periodic"
boundary_z = "periodic"
neighbor_order = 3
lambda_bubble = 0.0
[foam]
init = "voronoi"
width = 16
height = 12
depth = 10
bubbles = 48
bubble_area = 40
relax_mcs = 0
[cavity]
area_ratio = 0.0
[protocol]
kind = "coarsening"
temperature = 0.5
mcs = 20
measurements = 2
"""


def _three_d_run(froth_bin, tmp_path):
    config = tmp_path / "foam3d.toml"
    config.write_text(CONFIG)
    out = tmp_path / "run3"
    cli(froth_bin, "run", config, "--out", out)
    return out


def test_a_3d_lattice_is_z_y_x(froth_bin, tmp_path):
    run = froth.open_run(_three_d_run(froth_bin, tmp_path))
    assert run.dimensions == 3
    for mcs in run.snapshots:
        lat = run.lattice(mcs)
        assert lat.shape == (10, 12, 16) and lat.dtype == np.uint32
        # The file holds the same array: numpy's C order is x fastest, as froth writes it.
        assert (lat == np.load(run.path / "snapshots" / f"lattice_{mcs}.npy")).all()
        cells = run.cells(mcs)
        assert list(cells.columns) == ["id", "type", "volume", "surface", "faces", "x", "y", "z"]
        ids, counts = np.unique(lat, return_counts=True)
        table = dict(zip(cells["id"], cells["volume"]))
        assert all(table[i] == c for i, c in zip(ids, counts) if i != 0)
        # A cell's (x, y, z) is its centre of mass along axes 2, 1, 0 of the array: checked on
        # the cells that do not wrap round a periodic face, whose centre is the plain mean.
        checked = 0
        for _, row in cells[cells["id"] > 0].iterrows():
            z, y, x = np.nonzero(lat == row["id"])
            if max(np.ptp(z) / 10, np.ptp(y) / 12, np.ptp(x) / 16) >= 0.5:
                continue
            assert np.allclose([x.mean(), y.mean(), z.mean()], [row["x"], row["y"], row["z"]])
            checked += 1
        assert checked >= 10
    types = run.types(run.snapshots[-1])
    assert types.shape == (10, 12, 16)


def test_a_simulation_refuses_a_3d_config_with_where_to_go(tmp_path):
    config = tmp_path / "foam3d.toml"
    config.write_text(CONFIG)
    import pytest

    with pytest.raises(ValueError) as err:
        froth.Simulation(froth.Config.load(config))
    text = str(err.value)
    assert "\n" not in text and "foam.depth = 10" in text and "froth.run" in text, text
