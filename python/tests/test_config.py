"""Configs from Python: the CLI's defaults, keys and messages."""

from pathlib import Path

import pytest

import froth
from conftest import ROOT, cli


def test_defaults_are_the_cli_defaults(froth_bin):
    for kind in ["cycles", "coarsening", "stages"]:
        printed = cli(froth_bin, "config", "--kind", kind).stdout
        assert froth.Config.from_toml(printed) == froth.Config(kind)
        assert froth.Config(kind)["protocol.kind"] == kind


def test_toml_and_dict_round_trip():
    c = froth.Config()
    c.update({"protocol.temperature": 1.25, "foam.init": "hexagonal"}, protocol__cycles=7)
    assert froth.Config.from_toml(c.to_toml()) == c
    d = c.to_dict()
    assert d["protocol.temperature"] == 1.25 and d["protocol.cycles"] == 7
    assert froth.Config.from_dict(d) == c
    nested = froth.Config.from_dict({"protocol": {"temperature": 1.25, "cycles": 7}, "foam.init": "hexagonal"})
    assert nested == c
    assert set(c.keys()) == set(d)


def test_edit_by_attribute_and_key():
    c = froth.Config()
    c.protocol.temperature = 0.75
    assert c["protocol.temperature"] == 0.75 and c.protocol.temperature == 0.75
    c["model.lambda_bubble"] = 2  # an int for a float key, as TOML allows
    assert c.model.lambda_bubble == 2.0
    c.seed = 12
    assert c.seed == 12 and "seed = 12" in c.to_toml()
    other = c.copy()
    other.seed = 13
    assert c.seed == 12
    with pytest.raises(AttributeError, match="no section `nope`"):
        c.nope
    with pytest.raises(KeyError, match="no such config key"):
        c["protocol.nope"]


def test_stage_protocol_from_python():
    c = froth.Config("stages")
    c["protocol.stages"] = [
        {"do": "slide", "to_deg": 10, "steps": 2, "mcs": 5},
        {"do": "hold", "mcs": 10, "measure_every": 5},
    ]
    assert c["protocol.stages"][0]["to_deg"] == 10


def cli_message(froth_bin, *args):
    p = cli(froth_bin, *args, check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert line.startswith("error: ") and "\n" not in line
    return line[len("error: "):]


def test_bad_files_raise_the_cli_message(froth_bin, tmp_path):
    bad = sorted((ROOT / "tests" / "configs" / "bad").glob("*.toml"))
    assert len(bad) > 30
    for path in bad:
        expected = cli_message(froth_bin, "run", path, "--out", tmp_path / path.stem)
        with pytest.raises(ValueError) as err:
            froth.Simulation(froth.Config.load(path))
        assert str(err.value) == expected, path.name
        assert not (tmp_path / path.stem).exists()


@pytest.mark.parametrize(
    "key, value, text",
    [
        ("protocol.temperature", -1.0, "-1.0"),
        ("protocol.cycles", 0, "0"),
        ("foam.init", "square", '"square"'),
        ("nope.key", 1, "1"),
        ("protocol.nope", 1, "1"),
        ("engine.sampler", "fast", '"fast"'),
    ],
)
def test_bad_values_raise_the_cli_message(froth_bin, tmp_path, key, value, text):
    expected = cli_message(froth_bin, "run", "--set", f"{key}={text}", "--out", tmp_path / "r")
    c = froth.Config()
    with pytest.raises(ValueError) as err:
        c[key] = value
    # The CLI names its source `--set`, Python `config`; the rest is the same.
    assert expected.startswith("--set: ")
    assert str(err.value) == "config: " + expected[len("--set: "):]
    assert c == froth.Config(), "a refused edit leaves the config as it was"


def test_bad_python_values():
    c = froth.Config()
    with pytest.raises(ValueError, match="cannot be a"):
        c["protocol.temperature"] = object()
    with pytest.raises(ValueError, match="must be one of cycles, coarsening, stages"):
        froth.Config("shear")
    with pytest.raises(ValueError, match="key `seed`: must be an integer in 0"):
        c.seed = -3
    with pytest.raises(ValueError, match="cannot read config"):
        froth.Config.load("/nonexistent/froth.toml")
    with pytest.raises(ValueError, match="config must be"):
        froth.Simulation(3.5)


def test_seeds_beyond_i64_are_kept_whole(tmp_path):
    # Sweeps derive seeds over the whole u64 range; TOML integers stop at 2**63 - 1.
    big = 2**64 - 13
    c = froth.Config()
    c.seed = big
    assert c.seed == big and c["seed"] == big and c.to_dict()["seed"] == big
    assert c["protocol.temperature"] == 0.5 and c.protocol.cycles == 20
    assert f"seed = {big}" in c.to_toml()
    (tmp_path / "c.toml").write_text(c.to_toml())
    assert froth.Config.load(tmp_path / "c.toml") == c
    with pytest.raises(ValueError, match="does not fit in 64 bits"):
        c.seed = 2**64
    with pytest.raises(ValueError, match=r"key `seed`: must be an integer in 0..=18446744073709551615"):
        c.seed = 7.5


def test_a_value_nested_too_deep_or_holding_itself_is_refused():
    c = froth.Config("stages")
    loop = []
    loop.append(loop)
    with pytest.raises(ValueError, match=r"config key `protocol.stages`: lists and dicts nest deeper than 32 levels \(or hold themselves\)"):
        c["protocol.stages"] = loop
    deep = {}
    for _ in range(10_000):
        deep = {"a": deep}
    with pytest.raises(ValueError, match=r"config key `foam.init`: lists and dicts nest deeper than 32 levels"):
        c["foam.init"] = deep
