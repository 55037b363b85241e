"""highway-env closed loop: the simulator's true state -> cormp perception ->
libcormp_bridge.so -> MANEUVER -> DiscreteMetaAction; and the same episodes
with highway-env's own IDM+MOBIL vehicle as the ego (the baseline).

Frames: highway-env's world has y pointing to the right of the road direction
(lane 0 is leftmost, headings grow clockwise); cormp's ego frame has y to the
left. Every lateral quantity is negated on the way in; cormp's relative lane
+1 (left) is highway-env lane index - 1.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

import cormp_bridge as cb

warnings.filterwarnings("ignore", category=UserWarning)

ENVS = ("highway-v0", "highway-fast-v0", "merge-v0", "exit-v0")
# DiscreteMetaAction indices
A_LEFT, A_IDLE, A_RIGHT, A_FASTER, A_SLOWER = 0, 1, 2, 3, 4
# A 1 m/s grid of target speeds: FASTER/SLOWER move the speed setpoint by one
# step from the current speed, about 1.7 m/s^2 through highway-env's speed
# controller (gain 1/0.6 s), close to cormp's KLA/KLD accelerations.
TARGET_SPEEDS = [float(v) for v in range(0, 41)]
EPOCH_US = 1_700_000_000_000_000
VIEW_AHEAD_M, VIEW_BEHIND_M = 200.0, 100.0


def make_env(name: str, policy_hz: int = 5, sim_hz: int | None = None, duration: float | None = None):
    import gymnasium as gym
    import highway_env  # noqa: F401  (registers the environments)
    if name not in ENVS:
        raise SystemExit(f"unknown environment {name}: one of {', '.join(ENVS)}")
    env = gym.make(name)
    cfg = dict(env.unwrapped.config)
    if sim_hz is None:
        sim_hz = max(int(cfg["simulation_frequency"]), policy_hz)
    if sim_hz % policy_hz != 0:
        raise SystemExit(f"simulation frequency {sim_hz} Hz is not a multiple of the decision rate {policy_hz} Hz")
    upd = {"policy_frequency": policy_hz, "simulation_frequency": sim_hz,
           "action": {"type": "DiscreteMetaAction", "target_speeds": TARGET_SPEEDS},
           # The bridge reads the true state from the road; keep the observation small.
           "observation": {"type": "Kinematics", "vehicles_count": 5}}
    if name == "exit-v0":
        upd["observation"] = {"type": "ExitObservation", "vehicles_count": 5,
                              "features": ["presence", "x", "y", "vx", "vy", "cos_h", "sin_h"], "clip": False}
    if duration is not None:
        upd["duration"] = duration
    env.unwrapped.configure(upd)
    return env


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _mark(line_type: int) -> int:
    # highway-env LineType: NONE 0, STRIPED 1, CONTINUOUS 2, CONTINUOUS_LINE 3
    return {0: cb.MARK_NONE, 1: cb.MARK_DASHED}.get(int(line_type), cb.MARK_SOLID)


class HighwayScene:
    """Extracts the cormp perception of one ego from a highway-env road."""

    def __init__(self, env, name: str):
        self.env = env.unwrapped
        self.name = name
        self.prev_heading = None

    # -- lanes -------------------------------------------------------------------------------
    def _edge_lanes(self, a, b):
        return self.env.road.network.graph[a][b]

    def _next_edges(self, b):
        return list(self.env.road.network.graph.get(b, {}).keys())

    def _lane_type(self, a, b, k) -> int:
        if self.name == "merge-v0" and (a, b) == ("b", "c") and k == 2:
            return cb.LANE_ENTRY
        if self.name == "exit-v0" and (a, b) == ("1", "2") and k == self.env.config["lanes_count"]:
            return cb.LANE_EXIT
        return cb.LANE_DRIVING

    def _chain(self, a, b, k, s0: float):
        """Forward chain of lanes from (a, b, k): [(lane, s_start_in_chain)], s measured from the
        start of (a, b, k); follows the same index into the next edge (or the exit ramp)."""
        net = self.env.road.network
        out, s = [], 0.0
        lane = net.get_lane((a, b, k))
        out.append((lane, 0.0))
        s += lane.length
        cur_b, cur_k = b, k
        for _ in range(4):
            if s - s0 > VIEW_AHEAD_M:
                break
            nxt = None
            for c in self._next_edges(cur_b):
                lanes = self._edge_lanes(cur_b, c)
                if c != "exit" and cur_k < len(lanes):
                    nxt = (cur_b, c, cur_k)
                    break
            if nxt is None and "exit" in self._next_edges(cur_b) and \
                    cur_k == self.env.config.get("lanes_count", -1):
                nxt = (cur_b, "exit", 0)
            if nxt is None:
                break
            lane = net.get_lane(nxt)
            out.append((lane, s))
            s += lane.length
            cur_b, cur_k = nxt[1], nxt[2]
        return out, s

    def _ego_frame(self, ego, pts):
        """World points (N, 2) -> ego frame (x fwd, y left)."""
        d = np.asarray(pts, float) - ego.position
        c, s = math.cos(ego.heading), math.sin(ego.heading)
        x = c * d[:, 0] + s * d[:, 1]
        y_right = -s * d[:, 0] + c * d[:, 1]
        return x, -y_right

    def lanes(self, ego):
        a, b, k_ego = ego.lane_index
        n = len(self._edge_lanes(a, b))
        lane_ego = self.env.road.network.get_lane(ego.lane_index)
        s_ego, _ = lane_ego.local_coordinates(ego.position)
        out = []
        cand = [(a, b, k, 0.0) for k in range(n)]
        # Lanes that begin on the next edge (merge lane, exit lane): x_start ahead.
        for c in self._next_edges(b):
            if c == "exit":
                continue
            nl = self._edge_lanes(b, c)
            for k in range(n, len(nl)):
                cand.append((b, c, k, lane_ego.length - s_ego))
        for (ea, eb, k, x0) in cand:
            lane0 = self.env.road.network.get_lane((ea, eb, k))
            if x0 > 0.0:
                if x0 >= VIEW_AHEAD_M:
                    continue
                s_start, s_here = 0.0, -x0
            else:
                s_here, _ = lane0.local_coordinates(ego.position)
                s_start = max(0.0, s_here - VIEW_BEHIND_M)
            chain, total = self._chain(ea, eb, k, s_here)
            s_end = min(total, s_here + VIEW_AHEAD_M)
            if s_end - max(s_start, s_here) < 1.0 and x0 <= 0.0 and s_end < total:
                continue
            ss = np.linspace(max(s_start, s_here - 40.0), s_end, 24)
            pts = []
            for s in ss:
                for lane, off in reversed(chain):
                    if s >= off:
                        pts.append(lane.position(s - off, 0.0))
                        break
            xs, ys = self._ego_frame(ego, pts)
            lt = lane0.line_types
            left = cb.MARK_EDGE if k == 0 else _mark(lt[0])
            right = _mark(lt[1])
            try:
                nb = self.env.road.network.get_lane((ea, eb, k + 1))
                right = max(right, _mark(nb.line_types[0]))
            except (KeyError, IndexError):
                pass
            if not any(kk == k + 1 for (_, _, kk, _) in cand):
                right = cb.MARK_EDGE
            limit = lane0.speed_limit if lane0.speed_limit else 30.0
            out.append(cb.Lane(id=k, rel=k_ego - k, c=cb.fit_cubic(xs, ys),
                               x_start=float(xs[0]) if x0 <= 0.0 else float(x0),
                               x_end=float(s_end - s_here), width=float(lane0.width_at(0.0)),
                               mark_left=left, mark_right=right, speed_limit=float(limit),
                               type=self._lane_type(ea, eb, k)))
        # The first sample may sit behind x_start for lanes that start ahead: clamp.
        for ln in out:
            if ln.x_start >= ln.x_end:
                ln.x_end = ln.x_start + 1.0
        return out

    # -- route (exit-v0) -----------------------------------------------------------------------
    def route(self, ego):
        if self.name != "exit-v0":
            return None
        a, b, k = ego.lane_index
        n = self.env.config["lanes_count"]
        lane = self.env.road.network.get_lane(ego.lane_index)
        s, _ = lane.local_coordinates(ego.position)
        if (a, b) == ("0", "1"):
            # The exit lane (index n) begins at the end of this edge, beside lane n-1; it must be
            # reached before its own end, one edge further.
            nxt = self.env.road.network.get_lane(("1", "2", n))
            return (k - n, max(0.0, lane.length - s + nxt.length))
        if (a, b) == ("1", "2"):
            return (k - n, max(0.0, lane.length - s))
        return None

    # -- perception ---------------------------------------------------------------------------
    def perception(self, ego, utime: int, dt: float) -> cb.Perception:
        lane = self.env.road.network.get_lane(ego.lane_index)
        s, lat = lane.local_coordinates(ego.position)
        lane_heading = lane.heading_at(s)
        yaw_rate = 0.0
        if self.prev_heading is not None and dt > 0.0:
            yaw_rate = -_wrap(ego.heading - self.prev_heading) / dt
        self.prev_heading = ego.heading
        c, sn = math.cos(ego.heading), math.sin(ego.heading)
        objs = []
        others = [v for v in self.env.road.vehicles if v is not ego] + list(self.env.road.objects)
        for i, v in enumerate(others):
            d = v.position - ego.position
            x = c * d[0] + sn * d[1]
            y = -(-sn * d[0] + c * d[1])
            if x > VIEW_AHEAD_M or x < -VIEW_BEHIND_M or abs(y) > 40.0:
                continue
            vel = v.velocity if hasattr(v, "velocity") else np.zeros(2)
            vx = c * vel[0] + sn * vel[1]
            vy = -(-sn * vel[0] + c * vel[1])
            is_static = not hasattr(v, "target_speed") and float(np.hypot(*vel)) < 1e-6
            objs.append(cb.Obj(id=1 + i, cls=cb.CLS_STATIC if is_static else cb.CLS_CAR,
                               x=float(x), y=float(y), heading=-_wrap(v.heading - ego.heading),
                               vx=float(vx), vy=float(vy), length=float(v.LENGTH), width=float(v.WIDTH)))
        accel = float(ego.action.get("acceleration", 0.0)) if isinstance(ego.action, dict) else 0.0
        return cb.Perception(
            utime=utime, speed=max(0.0, float(ego.speed)), accel=accel, yaw_rate=yaw_rate,
            lat_offset=-float(lat), heading=-_wrap(ego.heading - lane_heading),
            length=float(ego.LENGTH), width=float(ego.WIDTH),
            odom=(float(ego.position[0]), -float(ego.position[1]), -float(ego.heading)),
            objects=objs, lanes=self.lanes(ego), route=self.route(ego))


def ttc_ahead(env, ego) -> float:
    """Time to collision with the nearest vehicle ahead in the ego's lane (inf if none closing)."""
    lane = env.road.network.get_lane(ego.lane_index)
    s_e, _ = lane.local_coordinates(ego.position)
    best = math.inf
    for v in list(env.road.vehicles) + list(env.road.objects):
        if v is ego:
            continue
        if not lane.on_lane(v.position, margin=0.0):
            continue
        s_v, _ = lane.local_coordinates(v.position)
        gap = s_v - s_e - 0.5 * (ego.LENGTH + v.LENGTH)
        if s_v <= s_e:
            continue
        closing = ego.speed - float(getattr(v, "speed", 0.0))
        if closing > 1e-6:
            best = min(best, max(0.0, gap) / closing)
    return best


def _lane_key(lane_index, n_lanes):
    a, b, k = lane_index
    return n_lanes if b == "exit" else int(k)


def run_episode(name: str, seed: int, driver: str, planner: cb.Planner | None = None,
                policy_hz: int = 5, sim_hz: int | None = None, duration: float | None = None,
                recorder=None, env=None, longitudinal: str = "accel") -> dict:
    """One episode; driver 'cormp' (needs planner) or 'idm' (highway-env's IDM+MOBIL as the ego).
    recorder(channel_name, utime, bytes) receives the perception messages when given."""
    from highway_env.vehicle.behavior import IDMVehicle
    from highway_env.vehicle.controller import MDPVehicle
    own_env = env is None
    if own_env:
        env = make_env(name, policy_hz, sim_hz, duration)
    env.reset(seed=seed)
    u = env.unwrapped
    dt = 1.0 / u.config["policy_frequency"]
    n_lanes = u.config.get("lanes_count", 2)
    ego = u.vehicle
    if driver == "idm":
        idm = IDMVehicle.create_from(ego)
        idm.target_speed = 40.0  # capped by each lane's speed limit inside IDM, as for cormp
        if name == "exit-v0":
            idm.plan_route_to("exit")
        u.road.vehicles[u.road.vehicles.index(ego)] = idm
        u.controlled_vehicles = [idm]
        ego = idm
    elif planner is None:
        raise ValueError("cormp driver needs a planner")
    else:
        planner.reset()
    scene = HighwayScene(env, name)
    rec_enc = cb.Encoder(_types()) if recorder is not None else None

    m = {"env": name, "seed": seed, "driver": driver, "steps": 0, "collision": 0, "dist_m": 0.0,
         "speed_sum": 0.0, "lane_changes": 0, "hard_brakes": 0, "flip_flops": 0, "ttc_low_steps": 0,
         "exit": 0, "decisions": {k: 0 for k in cb.MANEUVERS}, "fallbacks": 0, "rejected_inputs": 0,
         "applied_lateral": 0, "applied_speed": 0}
    last_lat = None  # (time, direction)
    prev_lane = (ego.lane_index[:2], _lane_key(ego.lane_index, n_lanes))
    prev_target = _lane_key(ego.target_lane_index, n_lanes)
    prev_speed = float(ego.speed)
    braking = False
    t = 0.0
    done = False
    max_steps = int(round(u.config.get("duration", 40) * u.config["policy_frequency"])) + 5
    for step in range(max_steps):
        utime = EPOCH_US + int(round(t * 1e6))
        action = A_IDLE
        if driver == "cormp" or recorder is not None:
            p = scene.perception(ego, utime, dt)
        if recorder is not None:
            for ch, data in rec_enc.encode(p):
                recorder(cb.CHANNELS[ch], utime, data)
        if driver == "cormp":
            planner.feed(p, utime)
            man, _ = planner.step(utime)
            m["decisions"][cb.MANEUVERS[man.maneuver]] += 1
            m["fallbacks"] += int(man.fallback != 0)
            before = float(ego.target_speed)
            action = apply_decision(ego, man, n_lanes, longitudinal)
            if action in (A_LEFT, A_RIGHT):
                m["applied_lateral"] += 1
            elif action in (A_FASTER, A_SLOWER) or abs(float(ego.target_speed) - before) > 0.05:
                m["applied_speed"] += 1
        _, _, terminated, truncated, info = env.step(action)
        t += dt
        m["steps"] += 1
        v = float(ego.speed)
        m["speed_sum"] += v
        m["dist_m"] += v * dt
        acc = (v - prev_speed) / dt
        if acc < -4.0 and not braking:
            m["hard_brakes"] += 1
        braking = acc < -4.0
        prev_speed = v
        if ttc_ahead(u, ego) < 2.0:
            m["ttc_low_steps"] += 1
        edge, key = ego.lane_index[:2], _lane_key(ego.lane_index, n_lanes)
        if key != prev_lane[1] and (edge == prev_lane[0] or key == n_lanes):
            m["lane_changes"] += 1
        prev_lane = (edge, key)
        # Lateral decisions: changes of the commanded target lane (cormp via the bridge, MOBIL in IDM).
        tgt = _lane_key(ego.target_lane_index, n_lanes)
        if tgt != prev_target:
            direction = 1 if tgt < prev_target else -1  # +1 left
            if last_lat is not None and last_lat[1] == -direction and t - last_lat[0] <= 4.0:
                m["flip_flops"] += 1
            last_lat = (t, direction)
        prev_target = tgt
        if info.get("is_success"):
            m["exit"] = 1
        if ego.crashed:
            m["collision"] = 1
        if terminated or truncated or ego.crashed:
            done = True
            break
    m["completed"] = int(done)
    m["time_s"] = t
    if planner is not None and driver == "cormp":
        m["rejected_inputs"] = sum(planner.counters()["rejected"].values())
    if own_env:
        env.close()
    _ = MDPVehicle
    return m


_TYPES = None


def _types():
    global _TYPES
    if _TYPES is None:
        _TYPES = cb.import_types(cb.build_dir())
    return _TYPES


# highway-env's speed controller: acceleration = (target_speed - speed) / TAU_S.
TAU_S = 0.6


def apply_decision(ego, man, n_lanes: int, longitudinal: str = "accel") -> int:
    """MANEUVER -> DiscreteMetaAction index.

    Lateral: CLL -> LANE_LEFT, CLR -> LANE_RIGHT, issued once: while highway-env already steers to
    cormp's target lane the step is IDLE (re-issuing LANE_LEFT would move a second lane).
    Longitudinal, longitudinal="discrete": KLA -> FASTER, KLS -> IDLE, KLD -> SLOWER, STOP -> target
    speed 0 (the setpoint moves one grid step from the current speed, whatever cormp's command).
    longitudinal="accel" (default): the setpoint is placed so that highway-env's speed controller
    produces cormp's commanded acceleration (target = v + TAU_S * accel_cmd; STOP ends at 0), and the
    action is IDLE, which keeps that setpoint. KLS follows a lead vehicle with a small deceleration,
    for example, which IDLE alone would not."""
    cur = int(ego.lane_index[2])
    want = cur - int(man.target_lane_rel)  # cormp +1 (left) = highway-env index - 1
    have = int(ego.target_lane_index[2])
    if man.maneuver in (cb.M_CLL, cb.M_CLR) or want != have:
        if want < have:
            return A_LEFT
        if want > have:
            return A_RIGHT
    if longitudinal == "accel":
        tgt = max(0.0, float(ego.speed) + TAU_S * float(man.accel_cmd_mps2))
        if man.maneuver == cb.M_STOP and float(ego.speed) < 0.5:
            tgt = 0.0
        ego.target_speed = tgt
        ego.speed_index = ego.speed_to_index(tgt)
        return A_IDLE
    if man.maneuver == cb.M_KLA:
        return A_FASTER
    if man.maneuver == cb.M_KLD:
        return A_SLOWER
    if man.maneuver == cb.M_STOP:
        ego.speed_index = 0
        ego.target_speed = 0.0
        return A_IDLE
    return A_IDLE
