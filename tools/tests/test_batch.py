"""Batch aggregation arithmetic on constructed summaries, and the pipeline with a stand-in replay."""
import json
import os
import stat
import sys

import pytest

import batch_replay
from fixtures import make_summary


def two_summaries():
    a = make_summary("a.lcmlog", cycles=100, duration=9.9, left=2, right=1,
                     agreement={"cormp": {"left": (2, [1.0, 2.0]), "right": (1, [3.0]), "pnm": (1, 0)},
                                "mobil": {"left": (1, [0.5]), "right": (0, []), "pnm": (0, 2)},
                                "sm1": {"left": (0, []), "right": (0, []), "pnm": (0, 0)},
                                "utility": {"left": (2, [4.0, 4.0]), "right": (1, [1.0]), "pnm": (3, 3)}},
                     efficiency={"driver": (20.0, 0.2), "cormp": (22.0, 0.3), "mobil": (21.0, 0.1),
                                 "sm1": (19.0, 0.0), "utility": (23.0, 0.5)})
    b = make_summary("b.lcmlog", cycles=300, duration=29.9, left=1, right=3,
                     agreement={"cormp": {"left": (0, []), "right": (2, [1.0, 1.0]), "pnm": (0, 1)},
                                "mobil": {"left": (1, [2.5]), "right": (3, [0.5, 0.5, 0.5]), "pnm": (1, 0)},
                                "sm1": {"left": (0, []), "right": (0, []), "pnm": (0, 0)},
                                "utility": {"left": (0, []), "right": (0, []), "pnm": (0, 0)}},
                     efficiency={"driver": (24.0, 0.6), "cormp": (26.0, 0.7), "mobil": (25.0, 0.5),
                                 "sm1": (23.0, 0.4), "utility": (27.0, 0.9)})
    return [a, b]


def test_aggregate_sums_and_weights():
    agg = batch_replay.aggregate(two_summaries())
    assert agg["replays"] == 2 and agg["cycles"] == 400
    assert agg["driver"] == {"lane_changes_left": 3, "lane_changes_right": 4}
    c = agg["agreement"]["cormp"]
    assert c["left"] == {"driver": 3, "matched": 2, "share": pytest.approx(0.6667), "mean_lead_s": 1.5}
    assert c["right"]["matched"] == 3 and c["right"]["share"] == pytest.approx(0.75)
    assert c["right"]["mean_lead_s"] == pytest.approx((3.0 + 1.0 + 1.0) / 3, abs=1e-4)   # over matched changes
    assert c["proposed_not_made"] == {"left": 1, "right": 1}
    assert c["all"] == {"driver": 7, "matched": 5, "share": pytest.approx(5 / 7, abs=1e-4)}
    m = agg["agreement"]["mobil"]
    assert m["left"]["mean_lead_s"] == pytest.approx(1.5) and m["right"]["share"] == 0.75
    assert m["proposed_not_made"] == {"left": 1, "right": 2}
    s = agg["agreement"]["sm1"]
    assert s["left"]["share"] == 0.0 and s["left"]["mean_lead_s"] is None            # no match: no lead time
    assert agg["efficiency"]["driver"]["avg_speed_mps"] == pytest.approx((20 * 100 + 24 * 300) / 400)
    assert agg["efficiency"]["utility"]["avg_accel_mps2"] == pytest.approx((0.5 * 100 + 0.9 * 300) / 400)


def test_aggregate_of_nothing():
    agg = batch_replay.aggregate([])
    assert agg["replays"] == 0 and agg["agreement"]["cormp"]["left"]["share"] is None
    assert "| cormp | 0/0 | - |" in batch_replay.format_table(agg)


def test_table_shows_the_figures():
    t = batch_replay.format_table(batch_replay.aggregate(two_summaries()))
    assert "| cormp | 2/3 | 66.7% | 1.50 | 3/4 | 75.0% | 1.67 | 1/1 |" in t
    assert "| driver | 23.00 | 0.500 |" in t


def test_pipeline_with_a_stand_in_replay(us101_dir, tmp_path):
    """Two scenarios, all their vehicles, through the batch with a replay stand-in that writes the
    agreed summary.json; the driver's lane changes it reads from CORMP_ROAD equal the converter's."""
    folder = tmp_path / "scen"
    folder.mkdir()
    for name in ("USA_US101-1_1_T-1.xml", "USA_US101-13_3_T-1.xml"):
        os.symlink(us101_dir / name, folder / name)
    fake = tmp_path / "cormp-replay"
    fake.write_text(f"#!/bin/sh\nexec '{sys.executable}' '{batch_replay.REPO / 'tools/tests/fake_replay.py'}' \"$@\"\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    out = tmp_path / "out"
    rc = batch_replay.main([str(folder), "-j", "2", "--replay", str(fake), "--out", str(out)])
    assert rc == 0
    agg = json.loads((out / "aggregate.json").read_text())
    assert agg["scenarios"] == 2 and agg["replays"] == 19 and not agg["failures"]
    conv = agg["converter_lane_changes"]
    assert (conv["left"], conv["right"]) == (agg["driver"]["lane_changes_left"], agg["driver"]["lane_changes_right"])
    assert len(list((out / "runs").iterdir())) == 19
