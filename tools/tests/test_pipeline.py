"""The real cormp-replay on the shipped and converted logs, then the pictures and the batch
(skipped when cormp-replay is not built: set CORMP_BUILD_DIR or CORMP_REPLAY)."""
import json
import os
import subprocess

import pytest

import batch_replay
import cormp_lcm as cl
import plot_replay


@pytest.fixture
def replay():
    p = batch_replay.find_replay(None)
    if p is None or not p.is_file():
        pytest.skip("cormp-replay not built (set CORMP_BUILD_DIR to the build folder or CORMP_REPLAY to the binary)")
    return p


def test_highway_replay_sees_the_generated_lane_changes_and_plots(replay, tmp_path):
    out = tmp_path / "highway"
    subprocess.run([str(replay), "--quiet", "--out", str(out), str(cl.REPO / "logs" / "highway.lcmlog")], check=True)
    summ = json.loads((out / "summary.json").read_text())
    assert summ["driver"]["lane_changes_left"] == 2 and summ["driver"]["lane_changes_right"] == 3
    assert summ["events"]["rejected"] == 0 and summ["events"]["read"] == summ["events"]["used"]
    assert summ["cycles"] == 799
    assert plot_replay.main([str(out)]) == 0
    assert all((out / f"{n}.png").stat().st_size > 10_000 for n in ("lateral", "resources", "profit", "speed"))


def test_urban_replay_accepts_every_event(replay, tmp_path):
    out = tmp_path / "urban"
    subprocess.run([str(replay), "--quiet", "--out", str(out), str(cl.REPO / "logs" / "urban.lcmlog")], check=True)
    summ = json.loads((out / "summary.json").read_text())
    assert summ["events"]["rejected"] == 0 and summ["events"]["read"] == 840
    assert summ["driver"]["lane_changes_left"] == 0 and summ["driver"]["lane_changes_right"] == 0
    assert summ["efficiency"]["driver"]["avg_speed_mps"] < 50 / 3.6


def test_batch_with_the_real_replay(replay, us101_dir, tmp_path):
    folder = tmp_path / "scen"
    folder.mkdir()
    os.symlink(us101_dir / "USA_US101-13_1_T-1.xml", folder / "USA_US101-13_1_T-1.xml")
    out = tmp_path / "out"
    assert batch_replay.main([str(folder), "-j", "2", "--replay", str(replay), "--out", str(out)]) == 0
    agg = json.loads((out / "aggregate.json").read_text())
    assert agg["replays"] == 43 and not agg["failures"]
    # the replay's driver detection finds exactly the converter's lane changes (4 left, 2 right)
    assert agg["converter_lane_changes"] == {"left": 4, "right": 2}
    assert agg["driver"] == {"lane_changes_left": 4, "lane_changes_right": 2}
    for p in batch_replay.PLANNERS:
        a = agg["agreement"][p]
        assert a["left"]["driver"] == 4 and 0 <= a["left"]["matched"] <= 4
