"""The CommonRoad -> LCM converter on real NGSIM files."""
import json

import pytest

import commonroad2lcm as c2l
import cormp_lcm as cl
from fake_replay import lane_changes

SCEN = "USA_US101-13_1_T-1.xml"   # 43 recorded vehicles, 6 of them change lanes


def events(path):
    out = {}
    for ut, ch, m in cl.read_log(path):
        out.setdefault(ch, []).append((ut, m))
    return out


def test_all_writes_one_log_per_vehicle(us101_dir, tmp_path):
    rc = c2l.main([str(us101_dir / SCEN), "--all", "-o", str(tmp_path)])
    assert rc == 0
    logs = sorted(tmp_path.glob("*.lcmlog"))
    assert len(logs) == 43
    assert logs[0].name.startswith("USA_US101-13_1_T-1_")
    meta = json.loads((tmp_path / "USA_US101-13_1_T-1_97.lcmlog.json").read_text())
    assert meta["ego_id"] == 97 and meta["steps"] == 41


def test_channels_utimes_and_contents(us101_dir, tmp_path):
    out = tmp_path / "v97.lcmlog"
    meta = c2l.Converter(str(us101_dir / SCEN)).convert(97, str(out))
    ev = events(out)
    assert set(ev) == {cl.CH_EGO, cl.CH_OBJECTS, cl.CH_ROAD, cl.CH_SIGNALS, cl.CH_ROUTE}
    n = meta["steps"]
    for ch, lst in ev.items():
        assert len(lst) == n, ch
        assert [m.seq for _, m in lst] == list(range(1, n + 1))
        ut = [u for u, _ in lst]
        assert all(b - a == 100_000 for a, b in zip(ut, ut[1:]))          # 0.1 s steps
        assert all(m.utime == u for u, m in lst)
    for _, road in ev[cl.CH_ROAD]:
        rels = [l.rel_index for l in road.lane[:road.n_lane]]
        assert rels.count(0) == 1 and len(set(rels)) == len(rels)
        for l in road.lane[:road.n_lane]:
            assert l.speed_limit_mps == pytest.approx(65 * 0.44704)         # US-101: 65 mph
            assert 2.5 < l.width_m < 4.5
            assert l.x_start_m < 0 < l.x_end_m
        lane0 = next(l for l in road.lane[:road.n_lane] if l.rel_index == 0)
        assert abs(lane0.c[0]) < 2.5                                         # the ego is in its lane
    for _, objs in ev[cl.CH_OBJECTS]:
        assert 0 < objs.n_obj <= 64
        d = [(o.x_m ** 2 + o.y_m ** 2) for o in objs.obj[:objs.n_obj]]
        assert d == sorted(d)                                                # nearest first
        assert all(o.cls == cl.CLS_CAR and o.exist_prob == 1.0 for o in objs.obj[:objs.n_obj])
        assert all(o.vx_mps > 0 for o in objs.obj[:objs.n_obj])             # all drive the ego's way
    ego = [m for _, m in ev[cl.CH_EGO]]
    assert all(10.0 < e.speed_mps < 30.0 and e.length_m > 3 for e in ego)
    assert all(abs(e.lat_offset_m) < 2.5 and abs(e.heading_rad) < 0.3 for e in ego)
    assert all(r.valid == 0 for _, r in ev[cl.CH_ROUTE])
    assert all(s.n_light == 0 for _, s in ev[cl.CH_SIGNALS])


def test_lane_change_left_of_a_known_vehicle(us101_dir, tmp_path):
    """Vehicle 97 changes one lane to the left 1.4 s into its recording: the rel-0 id becomes the id
    the +1 lane had one step before; nothing else changes the rel-0 id."""
    out = tmp_path / "v97.lcmlog"
    meta = c2l.Converter(str(us101_dir / SCEN)).convert(97, str(out))
    assert [(c["dir"], c["step"]) for c in meta["lane_changes"]] == [("left", 14)]
    roads = [m for _, m in events(out)[cl.CH_ROAD]]
    ids = [{l.rel_index: l.id for l in r.lane[:r.n_lane]} for r in roads]
    changes = [k for k in range(1, len(ids)) if ids[k][0] != ids[k - 1][0]]
    assert changes == [14]
    assert ids[14][0] == ids[13][1]
    assert lane_changes(out)[:2] == (1, 0)


def test_lane_change_right_of_a_known_vehicle(us101_dir, tmp_path):
    out = tmp_path / "v90.lcmlog"
    meta = c2l.Converter(str(us101_dir / SCEN)).convert(90, str(out))
    assert [c["dir"] for c in meta["lane_changes"]] == ["right"]
    assert lane_changes(out)[:2] == (0, 1)


def test_folder_counts_match_the_data_readme(us101_dir):
    """README of the data: 1187 recorded vehicles, 85 lane changes (58 left, 27 right) with the
    definition 'switches to a neighbour lanelet, not a successor, and stays there at least 1 s'."""
    n_obst = n_veh = left = right = 0
    for f in sorted(us101_dir.glob("*.xml")):
        conv = c2l.Converter(str(f))
        n_obst += len(conv.scenario.dynamic_obstacles)
        for vid in conv.vehicle_ids:
            n_veh += 1
            _, (_, ch) = conv.lanes_of(vid)
            left += sum(1 for c in ch if c["dir"] == "left")
            right += sum(1 for c in ch if c["dir"] == "right")
    assert n_obst == 1187
    assert n_veh == 1181            # six vehicles have a single state: no drive to replay
    assert (left, right) == (58, 27)


def test_peachtree_uses_the_speed_signs(peach_dir, tmp_path):
    out = tmp_path / "p.lcmlog"
    c2l.Converter(str(peach_dir / "USA_Peach-2_1_T-1.xml")).convert(371, str(out))
    limits = {round(l.speed_limit_mps, 4) for _, r in events(out)[cl.CH_ROAD] for l in r.lane[:r.n_lane]}
    assert limits and limits <= {15.6464, 11.176, 3.5763}


def test_bad_arguments_give_a_clear_error(us101_dir, tmp_path, capsys):
    assert c2l.main([str(tmp_path / "missing.xml"), "--all"]) == 2
    assert "no such file" in capsys.readouterr().err
    assert c2l.main([str(us101_dir / SCEN), "--ego-id", "999999", "-o", str(tmp_path / "x.lcmlog")]) == 2
    assert "no recorded vehicle 999999" in capsys.readouterr().err
    broken = tmp_path / "broken.xml"
    broken.write_text("<commonRoad><lanelet id='1'>")
    assert c2l.main([str(broken), "--all"]) == 2
    assert "cannot read" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["USA_Peach-2_1_T-1.xml", "USA_Peach-4_3_T-1.xml"])
def test_urban_lane_changes_show_in_the_road_message(peach_dir, tmp_path, name):
    """Peachtree splits lanes at every lanelet boundary and has turn pockets (successors, not lane
    changes): for every vehicle the rel-0 id takes the previous +1/-1 id exactly at the converter's
    lane changes, and no lane id repeats within a road message."""
    conv = c2l.Converter(str(peach_dir / name))
    total = 0
    for vid in conv.vehicle_ids:
        out = tmp_path / f"{vid}.lcmlog"
        meta = conv.convert(vid, str(out))
        assert lane_changes(out)[:2] == (meta["lane_changes_left"], meta["lane_changes_right"]), vid
        total += len(meta["lane_changes"])
        for _, road in events(out)[cl.CH_ROAD]:
            ids = [l.id for l in road.lane[:road.n_lane]]
            assert len(ids) == len(set(ids))
    assert total >= 1
