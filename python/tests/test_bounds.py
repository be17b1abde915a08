"""One rule per input, from Python: the bad temperature and shear angle that tests/bounds.rs
sends through a config file, `--set` and `froth view --live` get the same words here, from
`Config` (as `--set` is validated), `Simulation.run_mcs(temperature=)` and `slide_to`."""

import pytest

import froth

from conftest import cli

TEMPERATURE = "must be a finite number ≥ 0, got -1"
ANGLE = "must be an angle strictly between -45 and 45 degrees, got 50"


def message(excinfo):
    return str(excinfo.value)


def test_a_bad_temperature_gets_the_clis_message(froth_bin, small, tmp_path):
    cfg = small.copy()
    with pytest.raises(ValueError) as key:
        cfg["protocol.temperature"] = -1
    with pytest.raises(ValueError) as attribute:
        cfg.protocol.temperature = -1.0
    with pytest.raises(ValueError) as text:
        froth.Config.from_toml("[protocol]\ntemperature = -1.0\n")
    sim = froth.Simulation(small, seed=1)
    with pytest.raises(ValueError) as run_mcs:
        sim.run_mcs(1, temperature=-1)
    assert message(run_mcs) == f"temperature: {TEMPERATURE}"
    assert sim.mcs == 0, "a refused call runs nothing"
    set_ = cli(froth_bin, "run", "--set", "protocol.temperature=-1", "--out", tmp_path / "never", check=False)
    assert set_.returncode == 2 and not (tmp_path / "never").exists()
    for m in [message(key), message(attribute), message(text), message(run_mcs), set_.stderr.strip()]:
        assert m.endswith(TEMPERATURE), m
    assert "key `protocol.temperature`: " in message(key)
    assert cfg["protocol.temperature"] == small["protocol.temperature"], "a refused value is not kept"


def test_a_bad_shear_angle_gets_the_clis_message(froth_bin, small, tmp_path):
    sim = froth.Simulation(small, seed=1)
    with pytest.raises(ValueError) as to:
        sim.slide_to(50)
    assert message(to) == f"angle_deg: {ANGLE}"
    with pytest.raises(ValueError) as by:
        sim.slide_by(50.0)
    assert sim.angle_deg == 0.0, "a refused slide moves nothing"
    stages = froth.Config("stages")
    with pytest.raises(ValueError) as stage:
        stages["protocol.stages"] = [{"do": "slide", "to_deg": 50.0}]
    set_ = cli(
        froth_bin, "run", "--set", "protocol.kind=stages", "--set", 'protocol.stages=[{do="slide", to_deg=50}]',
        "--out", tmp_path / "never", check=False,
    )
    assert set_.returncode == 2
    for m in [message(to), message(by), message(stage), set_.stderr.strip()]:
        assert m.endswith(ANGLE), m
    sim.slide_to(44.5)
    assert sim.angle_deg == pytest.approx(44.5)
    sim.slide_to(-44.5)
    assert sim.angle_deg == pytest.approx(-44.5)
