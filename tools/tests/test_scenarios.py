"""The scenario generator: deterministic, and the drives it makes have what they promise."""
import hashlib

import cormp_lcm as cl
import gen_drives


def sha(p):
    return hashlib.sha256(p.read_bytes()).hexdigest()


def test_same_bytes_twice(tmp_path):
    a, b = tmp_path / "a.lcmlog", tmp_path / "b.lcmlog"
    gen_drives.gen_highway(str(a), seconds=20.0)
    gen_drives.gen_highway(str(b), seconds=20.0)
    assert a.stat().st_size > 0 and sha(a) == sha(b)
    c = tmp_path / "c.lcmlog"
    gen_drives.gen_highway(str(c), seconds=20.0, seed=2)
    assert sha(c) != sha(a)


def test_shipped_logs_are_what_the_generator_makes(tmp_path):
    """logs/highway and urban are the generator's default output, byte for byte, and every drive
    shipped in logs/ (these and the simulators' recordings) fits in 5 MB together."""
    h, u = tmp_path / "highway.lcmlog", tmp_path / "urban.lcmlog"
    gen_drives.gen_highway(str(h))
    gen_drives.gen_urban(str(u))
    logs = cl.REPO / "logs"
    assert sha(h) == sha(logs / "highway.lcmlog")
    assert sha(u) == sha(logs / "urban.lcmlog")
    assert sum(p.stat().st_size for p in logs.glob("*.lcmlog")) <= 5_000_000


def test_highway_driver_changes_lanes_both_ways():
    prev, left, right, n_obj = None, 0, 0, []
    for _, ch, m in cl.read_log(cl.REPO / "logs" / "highway.lcmlog"):
        if ch == cl.CH_ROAD:
            ids = {l.rel_index: l.id for l in m.lane[:m.n_lane]}
            assert m.n_lane == 4
            if prev and ids[0] != prev[0]:
                left += ids[0] == prev.get(1)
                right += ids[0] == prev.get(-1)
            prev = ids
        elif ch == cl.CH_OBJECTS:
            n_obj.append(m.n_obj)
    assert left >= 2 and right >= 2
    assert 8 <= sum(n_obj) / len(n_obj) <= 30


def test_urban_light_turns_green_and_pedestrian_crosses():
    states, ped_y, crosswalks, stopped = [], [], 0, False
    for ut, ch, m in cl.read_log(cl.REPO / "logs" / "urban.lcmlog"):
        if ch == cl.CH_SIGNALS:
            states += [l.state for l in m.light[:m.n_light]]
            crosswalks += m.n_crosswalk
        elif ch == cl.CH_OBJECTS:
            ped_y += [o.y_m for o in m.obj[:m.n_obj] if o.cls == cl.CLS_PEDESTRIAN]
        elif ch == cl.CH_EGO and m.speed_mps < 0.1:
            stopped = True
    assert states[0] == cl.LIGHT_RED and states[-1] == cl.LIGHT_GREEN
    first_green = states.index(cl.LIGHT_GREEN)
    assert all(s == cl.LIGHT_RED for s in states[:first_green])
    assert crosswalks > 0
    assert min(ped_y) < -3.0 and max(ped_y) > 6.0      # from the right kerb across the road
    assert stopped                                      # the driver stops at the red light
