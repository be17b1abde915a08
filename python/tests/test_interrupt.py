"""Ctrl-C: a long call raises KeyboardInterrupt within a second and leaves the engine
consistent; an interrupted run continues to the run it would have been."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import froth
from conftest import cli, write_config


def interrupt_after(seconds):
    """Sends this process SIGINT (Ctrl-C) after `seconds`; returns a list holding the time."""
    sent = []

    def fire():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Timer(seconds, fire).start()
    return sent


def test_keyboard_interrupt_during_run_mcs(small):
    sim = froth.Simulation(small, seed=6)
    sent = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        sim.run_mcs(10**9, temperature=0.5)
    latency = time.monotonic() - sent[0]
    assert latency < 1.0, f"KeyboardInterrupt came {latency:.2f} s after Ctrl-C"
    done = sim.mcs
    assert 0 < done < 10**9
    # Stopped between two MCS: the state is that of a run of exactly `done` MCS.
    ref = froth.Simulation(small, seed=6)
    ref.run_mcs(done, temperature=0.5)
    assert np.array_equal(sim.lattice, ref.lattice) and sim.energy == ref.energy
    sim.run_mcs(5, temperature=0.5)
    assert sim.mcs == done + 5


def test_keyboard_interrupt_during_protocol(small):
    long = small.copy()
    long["protocol.cycles"] = 400
    sim = froth.Simulation(long, seed=6)
    sent = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    assert time.monotonic() - sent[0] < 1.0
    assert not sim.finished
    sim_rows = len(sim.rows["mcs"])
    ref = froth.Simulation(long, seed=6)
    while len(ref.rows["mcs"]) < sim_rows:
        ref.substep()
    # The protocol paused mid-step; finishing that step reaches the reference's next row.
    sim.substep()
    ref.substep()
    assert np.array_equal(sim.lattice, ref.lattice)


def test_interrupted_run_resumes_to_the_cli_run(froth_bin, tmp_path, small):
    long = small.copy()
    long["protocol.cycles"] = 150
    out = tmp_path / "py"
    sent = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt, match="stopped at a checkpoint"):
        froth.run(long, out=out, seed=3)
    assert time.monotonic() - sent[0] < 1.0
    assert (out / "checkpoint.bin").is_file() and not froth.open_run(out).complete
    r = froth.resume(out)
    assert r.complete
    cli(froth_bin, "run", write_config(tmp_path / "c.toml", long), "--seed", 3, "--out", tmp_path / "cli")
    for name in ["timeseries.csv", "tracks.csv", "summary.json"]:
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_ctrl_c_stops_a_run_drawing_its_progress_bar(tmp_path, small):
    # The bar is Python code, where a pending Ctrl-C is raised: the run must stop at a
    # checkpoint all the same (it used to go on in the background, holding its lock).
    long = small.copy()
    long["protocol.cycles"] = 150
    out = tmp_path / "bar"
    sent = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt, match="stopped at a checkpoint"):
        froth.run(long, out=out, seed=3, progress=True)
    assert time.monotonic() - sent[0] < 1.0
    size = (out / "timeseries.csv").stat().st_size
    time.sleep(0.3)
    assert (out / "timeseries.csv").stat().st_size == size, "the run went on"
    assert froth.resume(out).complete


def test_a_failing_progress_bar_stops_the_run_it_draws(tmp_path, small, monkeypatch):
    import froth._progress

    class Broken:
        def __init__(self, total, unit):
            self.calls = 0

        def update_to(self, done):
            self.calls += 1
            if self.calls == 3:
                raise RuntimeError("the bar broke")

        def close(self):
            pass

    monkeypatch.setattr(froth._progress, "bar", Broken)
    long = small.copy()
    long["protocol.cycles"] = 150
    out = tmp_path / "broken"
    with pytest.raises(RuntimeError, match="the bar broke"):
        froth.run(long, out=out, seed=3, progress=True)
    assert (out / "checkpoint.bin").is_file() and not froth.open_run(out).complete
    monkeypatch.undo()
    assert froth.resume(out).complete
