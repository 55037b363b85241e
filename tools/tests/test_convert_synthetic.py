"""The converter on a small CommonRoad scenario built in the test: a traffic light with a stop line,
line markings and lanelet types from the map, and a lane change to the left."""
import numpy as np
import pytest

import commonroad2lcm as c2l
import cormp_lcm as cl

from commonroad.common.common_lanelet import LaneletType, LineMarking, StopLine  # noqa: E402
from commonroad.geometry.obstacle_shapes.rect_obstacle_shape import RectObstacleShape  # noqa: E402
from commonroad.prediction.prediction import TrajectoryPrediction  # noqa: E402
from commonroad.scenario.lanelet import Lanelet, LaneletNetwork  # noqa: E402
from commonroad.scenario.obstacle import DynamicObstacle, ObstacleType  # noqa: E402
from commonroad.scenario.scenario import Scenario  # noqa: E402
from commonroad.scenario.state import ExtendedPMState, InitialState  # noqa: E402
from commonroad.scenario.traffic_light import (TrafficLight, TrafficLightCycle,  # noqa: E402
                                               TrafficLightCycleElement, TrafficLightState)
from commonroad.scenario.trajectory import Trajectory  # noqa: E402

W = 3.5
STOP_X = 180.0


def lanelet(lid, y, **kw):
    x = np.linspace(0.0, 200.0, 41)
    c = np.stack([x, np.full_like(x, y)], axis=1)
    return Lanelet(c + [0, W / 2], c, c - [0, W / 2], lid, **kw)


def vehicle(oid, x0, y_of_step, steps, v=10.0, otype=ObstacleType.CAR):
    shape = RectObstacleShape(width=1.8, length=4.5)
    states = []
    for k in range(steps):
        y, y_next = y_of_step(k), y_of_step(k + 1)
        psi = float(np.arctan2((y_next - y) / 0.1, v))
        states.append(((x0 + v * 0.1 * k, y), psi))
    init = InitialState(time_step=0, position=np.array(states[0][0]), orientation=states[0][1], velocity=v,
                        acceleration=0.0, yaw_rate=0.0, slip_angle=0.0)
    traj = [ExtendedPMState(time_step=k, position=np.array(p), orientation=psi, velocity=v, acceleration=0.0)
            for k, (p, psi) in enumerate(states) if k > 0]
    return DynamicObstacle(oid, otype, shape, init, TrajectoryPrediction(Trajectory(1, traj), shape))


@pytest.fixture
def scenario():
    sc = Scenario(0.1)
    light_stop = StopLine(np.array([STOP_X, -W / 2]), np.array([STOP_X, W / 2]), LineMarking.SOLID)
    net = LaneletNetwork()
    net.add_lanelet(lanelet(1, 0.0, adjacent_left=2, adjacent_left_same_direction=True, adjacent_right=3,
                            adjacent_right_same_direction=True, line_marking_left_vertices=LineMarking.DASHED,
                            line_marking_right_vertices=LineMarking.SOLID, stop_line=light_stop))
    net.add_lanelet(lanelet(2, W, adjacent_right=1, adjacent_right_same_direction=True,
                            line_marking_left_vertices=LineMarking.SOLID_SOLID,
                            line_marking_right_vertices=LineMarking.DASHED))
    net.add_lanelet(lanelet(3, -W, adjacent_left=1, adjacent_left_same_direction=True,
                            lanelet_type={LaneletType.SHOULDER}))
    cycle = TrafficLightCycle([TrafficLightCycleElement(TrafficLightState.RED, 40),
                               TrafficLightCycleElement(TrafficLightState.GREEN, 400)])
    net.add_traffic_light(TrafficLight(7, np.array([STOP_X, -3.0]), cycle), {1})
    sc.add_objects(net)
    # the subject: lane 1, moves to lane 2 between steps 50 and 80 (centre on the boundary at step 65, across it at 66)
    lat = lambda k: 0.0 if k < 50 else W if k > 80 else W * (k - 50) / 30.0  # noqa: E731
    sc.add_objects(vehicle(100, 70.0, lat, 100))
    sc.add_objects(vehicle(101, 100.0, lambda k: W, 100, v=11.0))
    sc.add_objects(vehicle(102, 90.0, lambda k: 0.0, 100, v=1.0, otype=ObstacleType.PEDESTRIAN))
    return sc


def test_lights_markings_types_and_a_lane_change(scenario, tmp_path):
    conv = c2l.Converter(None, scenario=scenario, name="synthetic")
    assert conv.vehicle_ids == [100, 101, 102]
    out = tmp_path / "s.lcmlog"
    meta = conv.convert(100, str(out))
    assert [(c["dir"], c["step"], c["from_lane"], c["to_lane"]) for c in meta["lane_changes"]] == [("left", 66, 1, 2)]
    ego, sig, road, objs = [], [], [], []
    for _, ch, m in cl.read_log(out):
        {cl.CH_EGO: ego, cl.CH_SIGNALS: sig, cl.CH_ROAD: road, cl.CH_OBJECTS: objs}.get(ch, []).append(m)
    # the light: red for 40 steps then green, stop line distance from the ego centre
    for k, s in enumerate(sig):
        assert s.n_light == 1
        li = s.light[0]
        assert li.lane_id == 1
        assert li.state == (cl.LIGHT_RED if k < 40 else cl.LIGHT_GREEN)
        # exact while the ego drives straight; along its own x axis (turned by up to 0.12 rad) later
        assert li.stop_line_x_m == pytest.approx(STOP_X - (70.0 + k), abs=0.05 if k < 50 else 1.0)
    # lanes: the map's markings, the shoulder is restricted; after the change rel 0 is lane 2
    first = {l.rel_index: l for l in road[0].lane[:road[0].n_lane]}
    assert sorted(first) == [-1, 0, 1]
    assert (first[0].id, first[0].mark_left, first[0].mark_right) == (1, cl.MARK_DASHED, cl.MARK_SOLID)
    assert (first[1].id, first[1].mark_left) == (2, cl.MARK_DOUBLE)
    assert (first[-1].id, first[-1].type, first[-1].restricted) == (3, cl.LANE_SHOULDER, 1)
    assert first[1].c[0] == pytest.approx(W, abs=0.01) and first[-1].c[0] == pytest.approx(-W, abs=0.01)
    ids = [{l.rel_index: l.id for l in r.lane[:r.n_lane]} for r in road]
    assert ids[65][0] == 1 and ids[66][0] == 2 and ids[65][1] == 2 and ids[66][-1] == 1
    # the ego's offset from its lane centre: 0, then left of lane 1, then right of lane 2
    assert ego[10].lat_offset_m == pytest.approx(0.0, abs=1e-6)
    assert ego[65].lat_offset_m == pytest.approx(W / 2, abs=1e-6) and ego[66].lat_offset_m < -1.5
    assert ego[10].speed_mps == pytest.approx(10.0)
    # objects in the ego frame, pedestrian class, nearest first
    o = {x.id: x for x in objs[0].obj[:objs[0].n_obj]}
    assert o[101].x_m == pytest.approx(30.0) and o[101].y_m == pytest.approx(W) and o[101].vx_mps == pytest.approx(11.0)
    assert o[102].cls == cl.CLS_PEDESTRIAN and o[102].x_m == pytest.approx(20.0)
    assert [x.id for x in objs[0].obj[:objs[0].n_obj]] == [102, 101]
