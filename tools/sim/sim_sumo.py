"""SUMO closed loop: scenarios generated at run time with SUMO's own tools
(netgenerate, randomTrips), the ego's true state -> cormp perception ->
libcormp_bridge.so -> MANEUVER -> setSpeed / changeLane, with the ego's own
safety overrides switched off; and the same runs with SUMO's default driver
as the ego (the baseline).

Frames: SUMO positions are the front bumper's centre, angles in degrees
clockwise from north; lane 0 is the rightmost. cormp's ego frame has its
origin at the footprint centre, x forward, y left; cormp's relative lane +1
(left) is SUMO lane index + 1.
"""
from __future__ import annotations

import math
import os
import random
import subprocess
import sys
import tempfile
from pathlib import Path

import cormp_bridge as cb

EPOCH_US = 1_700_000_000_000_000
STEP_S = 0.1
VIEW_M = 120.0
# Speed mode 6: keep only the vehicle's physical acceleration and deceleration limits; safe speed,
# right of way and red-light braking (bits 0, 3, 4) are off, so the ego's speed is cormp's alone.
SPEED_MODE_CORMP = 6
# Lane change mode 0: no lane change of SUMO's own, and cormp's requests are executed without
# SUMO checking the gaps.
LC_MODE_CORMP = 0
EGO_TYPE = "cormp_ego"
LC_DURATION_S = 4.0


def sumo_home() -> Path:
    import sumo
    return Path(sumo.SUMO_HOME)


def _bin(name: str) -> str:
    return str(sumo_home() / "bin" / name)


def _run(cmd: list[str]) -> None:
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd[:3])} failed:\n{r.stdout[-2000:]}")


def generate(kind: str, seed: int, out_dir: Path, end_s: float = 400.0) -> dict:
    """Write the network and traffic of one scenario into out_dir with netgenerate and randomTrips."""
    out_dir.mkdir(parents=True, exist_ok=True)
    net = out_dir / f"{kind}.net.xml"
    rt = str(sumo_home() / "tools" / "randomTrips.py")
    py = sys.executable
    if kind == "urban":
        # 4x4 signalized grid, 2 lanes per direction, sidewalks, pedestrian crossings.
        _run([_bin("netgenerate"), "--grid", "--grid.number=4", "--grid.length=150",
              "--grid.attach-length=100", "-L", "2", "--default.speed", "13.89",
              "-j", "traffic_light", "--tls.default-type", "static", "--sidewalks.guess", "true",
              "--crossings.guess", "true", "--walkingareas", "true", "--no-turnarounds", "true",
              "--no-warnings", "true", "--seed", str(seed), "-o", str(net)])
        _run([py, rt, "-n", str(net), "-o", str(out_dir / "trips.xml"), "-r", str(out_dir / "cars.rou.xml"),
              "-b", "0", "-e", str(end_s), "-p", "1.2", "--fringe-factor", "5", "--seed", str(seed),
              "--validate", "--trip-attributes", 'departLane="best" departSpeed="max"'])
        _run([py, rt, "-n", str(net), "-o", str(out_dir / "ptrips.xml"), "-r", str(out_dir / "peds.rou.xml"),
              "-b", "0", "-e", str(end_s), "-p", "2.0", "--pedestrians", "--prefix", "p",
              "--max-distance", "600", "--seed", str(seed)])
        routes = [out_dir / "cars.rou.xml", out_dir / "peds.rou.xml"]
    elif kind == "highway":
        # A straight 3-lane motorway in both directions, 5 x 500 m, dense traffic.
        _run([_bin("netgenerate"), "--grid", "--grid.x-number=6", "--grid.y-number=1",
              "--grid.x-length=500", "-L", "3", "--default.speed", "33.33", "-j", "priority",
              "--no-turnarounds", "true", "--no-warnings", "true", "--seed", str(seed), "-o", str(net)])
        _run([py, rt, "-n", str(net), "-o", str(out_dir / "trips.xml"), "-r", str(out_dir / "cars.rou.xml"),
              "-b", "0", "-e", str(end_s), "-p", "0.6", "--fringe-factor", "1000", "--seed", str(seed),
              "--validate", "--trip-attributes", 'departLane="random" departSpeed="max"'])
        routes = [out_dir / "cars.rou.xml"]
    else:
        raise SystemExit(f"unknown SUMO scenario {kind}: urban or highway")
    return {"net": net, "routes": routes, "kind": kind}


def ego_route(scn: dict, seed: int) -> tuple[str, str]:
    """Origin and destination edges of the ego, drawn from the seed: from a fringe edge into the
    network to a fringe edge on another side (the urban ego turns at some junctions)."""
    import sumolib
    net = sumolib.net.readNet(str(scn["net"]))
    rng = random.Random(seed * 7919 + 17)
    edges = [e for e in net.getEdges() if e.getFunction() == "" and e.allows("passenger")]
    if scn["kind"] == "highway":
        west = min(edges, key=lambda e: e.getFromNode().getCoord()[0] if
                   e.getToNode().getCoord()[0] > e.getFromNode().getCoord()[0] else 1e9)
        east = max(edges, key=lambda e: e.getToNode().getCoord()[0] if
                   e.getToNode().getCoord()[0] > e.getFromNode().getCoord()[0] else -1e9)
        return west.getID(), east.getID()

    def side(node_id):
        for s in ("left", "right", "top", "bottom"):
            if node_id.startswith(s):
                return s
        return None
    starts = [e for e in edges if side(e.getFromNode().getID())]
    ends = [e for e in edges if side(e.getToNode().getID())]
    starts.sort(key=lambda e: e.getID())
    ends.sort(key=lambda e: e.getID())
    a = rng.choice(starts)
    b = rng.choice([e for e in ends if side(e.getToNode().getID()) != side(a.getFromNode().getID())])
    return a.getID(), b.getID()


def _sumo_cmd(scn: dict, seed: int, extra: list[str] | None = None) -> list[str]:
    return [_bin("sumo"), "-n", str(scn["net"]), "-r", ",".join(str(r) for r in scn["routes"]),
            "--step-length", str(STEP_S), "--seed", str(seed), "--no-step-log", "true",
            "--no-warnings", "true", "--collision.action", "warn", "--collision.check-junctions", "true",
            "--time-to-teleport", "-1", "--ignore-route-errors", "true",
            # Lane changes take time, as cormp plans them (lc_duration_s 4 s), for every vehicle.
            "--lanechange.duration", str(LC_DURATION_S),
            ] + (extra or [])


def _light(c: str) -> int:
    if c in "Gg":
        return cb.LIGHT_GREEN
    if c in "yY":
        return cb.LIGHT_AMBER
    if c in "rRus":
        return cb.LIGHT_RED
    return cb.LIGHT_UNKNOWN


class SumoScene:
    """Extracts the cormp perception of the ego from a running SUMO (traci or libsumo module)."""

    def __init__(self, traci, net, ego: str):
        self.t = traci
        self.net = net  # sumolib network: crossings' geometry
        self.ego = ego
        self.lane_ids: dict[str, int] = {}
        self.obj_ids: dict[str, int] = {}
        self.links: dict[str, list] = {}
        self.crossings = []  # (edge id, shape, width)
        for e in net.getEdges(withInternal=True):
            if e.getFunction() == "crossing":
                ln = e.getLanes()[0]
                self.crossings.append((e.getID(), ln.getShape(), ln.getWidth()))
        self.prev_angle = None

    def lane_id(self, sumo_lane: str) -> int:
        if sumo_lane not in self.lane_ids:
            self.lane_ids[sumo_lane] = len(self.lane_ids) + 1
        return self.lane_ids[sumo_lane]

    def obj_id(self, name: str) -> int:
        if name not in self.obj_ids:
            self.obj_ids[name] = len(self.obj_ids) + 1
        return self.obj_ids[name]

    def pose(self):
        """Ego footprint centre (x, y), heading (rad, CCW from east), length, width."""
        t, e = self.t, self.ego
        x, y = t.vehicle.getPosition(e)
        h = math.radians(90.0 - t.vehicle.getAngle(e))
        L = t.vehicle.getLength(e)
        return x - 0.5 * L * math.cos(h), y - 0.5 * L * math.sin(h), h, L, t.vehicle.getWidth(e)

    def to_ego(self, pose, px, py):
        ex, ey, h = pose[0], pose[1], pose[2]
        dx, dy = px - ex, py - ey
        c, s = math.cos(h), math.sin(h)
        return c * dx + s * dy, -s * dx + c * dy

    def _lane_points(self, pose, lane: str, route_rest: list[str]):
        """Centre-line samples of a lane and its continuation along the route, ego frame; returns
        (points, x_end, continues)."""
        t = self.t
        pts = list(t.lane.getShape(lane))
        cont = False
        nxt_edge = route_rest[0] if route_rest else None
        if nxt_edge is not None:
            for link in t.lane.getLinks(lane):
                to_lane = link[0]
                if to_lane.rsplit("_", 1)[0] == nxt_edge:
                    via = link[4] if len(link) > 4 else ""
                    if via:
                        pts += list(t.lane.getShape(via))
                    pts += list(t.lane.getShape(to_lane))
                    cont = True
                    break
        elif route_rest == []:
            cont = True  # last edge of the route: the lane simply runs on
        own = len(t.lane.getShape(lane))
        if not lane.startswith(":"):
            # On a normal edge the polynomial is the lane's own (straight-line) shape; the
            # continuation through the junction only decides whether the lane goes on.
            pts = pts[:own]
        xy = [self.to_ego(pose, px, py) for (px, py) in pts]
        # Densify polyline segments so a cubic fit sees the shape, not just its corners.
        dense = []
        for (x0, y0), (x1, y1) in zip(xy, xy[1:]):
            n = max(1, int(math.hypot(x1 - x0, y1 - y0) / 5.0))
            for k in range(n):
                dense.append((x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n))
        if xy:
            dense.append(xy[-1])
        x_end = max((p[0] for p in dense), default=0.0)
        if cont:
            x_end = VIEW_M
        return dense, x_end, cont

    def perception(self, utime: int) -> cb.Perception:
        t, e = self.t, self.ego
        pose = self.pose()
        speed = t.vehicle.getSpeed(e)
        lane = t.vehicle.getLaneID(e)
        edge = t.vehicle.getRoadID(e)
        route = t.vehicle.getRoute(e)
        ri = t.vehicle.getRouteIndex(e)
        rest = list(route[ri + 1:]) if ri >= 0 else []
        yaw_rate = 0.0
        if self.prev_angle is not None:
            yaw_rate = -math.radians(((t.vehicle.getAngle(e) - self.prev_angle + 180.0) % 360.0) - 180.0) / STEP_S
        self.prev_angle = t.vehicle.getAngle(e)
        lanes = []
        lat_off = 0.0
        heading = 0.0
        if not edge.startswith(":"):
            ego_idx = t.vehicle.getLaneIndex(e)
            n = t.edge.getLaneNumber(edge)
            driving = [k for k in range(n) if "passenger" in t.lane.getAllowed(f"{edge}_{k}") or
                       not t.lane.getAllowed(f"{edge}_{k}")]
            driving = [k for k in driving if "passenger" not in t.lane.getDisallowed(f"{edge}_{k}")]
            for k in driving:
                lid = f"{edge}_{k}"
                pts, x_end, cont = self._lane_points(pose, lid, rest)
                ahead = [p for p in pts if -40.0 <= p[0] <= VIEW_M]
                if len(ahead) < 2:
                    continue
                x_end = min(x_end, VIEW_M)
                mark_l = cb.MARK_DOUBLE if k == max(driving) else cb.MARK_DASHED
                mark_r = cb.MARK_EDGE if k == min(driving) else cb.MARK_DASHED
                lanes.append(cb.Lane(
                    id=self.lane_id(lid), rel=k - ego_idx,
                    c=cb.fit_cubic([p[0] for p in ahead], [p[1] for p in ahead]),
                    x_start=max(-40.0, min(p[0] for p in ahead)), x_end=max(x_end, -39.0),
                    width=t.lane.getWidth(lid), mark_left=mark_l, mark_right=mark_r,
                    speed_limit=t.lane.getMaxSpeed(lid)))
            lat_off = t.vehicle.getLateralLanePosition(e)
            lane_h = self._lane_heading(lane, t.vehicle.getLanePosition(e))
            heading = ((pose[2] - lane_h + math.pi) % (2 * math.pi)) - math.pi
        else:
            # Inside a junction: the internal lane is the ego lane.
            pts, _, _ = self._lane_points(pose, lane, rest)
            win = _local_window(pts, 50.0)
            xs = [p[0] for p in win]
            span = max(xs) - min(xs)
            c = cb.fit_cubic(xs, [p[1] for p in win]) if span >= 30.0 else \
                tuple(list(cb.fit_cubic(xs, [p[1] for p in win])[:2]) + [0.0, 0.0])
            lanes.append(cb.Lane(id=self.lane_id(lane), rel=0, c=c,
                                 x_start=max(-40.0, min(xs)), x_end=min(VIEW_M, max(xs) + 30.0),
                                 width=t.lane.getWidth(lane), mark_left=cb.MARK_NONE,
                                 mark_right=cb.MARK_NONE, speed_limit=t.lane.getMaxSpeed(lane)))
        objs = self._objects(pose)
        lights = self._lights(pose, edge, rest, lanes)
        cws = self._crosswalks(pose, next((ln for ln in lanes if ln.rel == 0), None), pose[4])
        route_msg = None
        if not edge.startswith(":"):
            best = [b for b in t.vehicle.getBestLanes(e) if b[0] == lane]
            if best:
                off = int(best[0][3])
                route_msg = (off, max(0.0, float(best[0][1]) - t.vehicle.getLanePosition(e)))
        return cb.Perception(
            utime=utime, speed=max(0.0, speed), accel=t.vehicle.getAcceleration(e), yaw_rate=yaw_rate,
            lat_offset=lat_off, heading=heading, length=pose[3], width=pose[4],
            odom=(pose[0], pose[1], pose[2]), objects=objs, lanes=lanes, lights=lights,
            crosswalks=cws, route=route_msg)

    def _lane_heading(self, lane: str, pos: float) -> float:
        shape = self.t.lane.getShape(lane)
        acc = 0.0
        for (x0, y0), (x1, y1) in zip(shape, shape[1:]):
            seg = math.hypot(x1 - x0, y1 - y0)
            if acc + seg >= pos or (x1, y1) == shape[-1]:
                return math.atan2(y1 - y0, x1 - x0)
            acc += seg
        return 0.0

    def _objects(self, pose):
        t = self.t
        out = []
        c, s = math.cos(pose[2]), math.sin(pose[2])
        for v in t.vehicle.getIDList():
            if v == self.ego:
                continue
            x, y = t.vehicle.getPosition(v)
            if abs(x - pose[0]) > VIEW_M or abs(y - pose[1]) > VIEW_M:
                continue
            h = math.radians(90.0 - t.vehicle.getAngle(v))
            L, W, sp = t.vehicle.getLength(v), t.vehicle.getWidth(v), t.vehicle.getSpeed(v)
            cx, cy = x - 0.5 * L * math.cos(h), y - 0.5 * L * math.sin(h)
            ex, ey = self.to_ego(pose, cx, cy)
            if ex > VIEW_M or ex < -60.0 or abs(ey) > 60.0:
                continue
            vx, vy = sp * math.cos(h), sp * math.sin(h)
            out.append(cb.Obj(id=self.obj_id(v), cls=cb.CLS_CAR, x=ex, y=ey,
                              heading=((h - pose[2] + math.pi) % (2 * math.pi)) - math.pi,
                              vx=c * vx + s * vy, vy=-s * vx + c * vy, length=L, width=W))
        for p in t.person.getIDList():
            x, y = t.person.getPosition(p)
            ex, ey = self.to_ego(pose, x, y)
            if ex > 80.0 or ex < -20.0 or abs(ey) > 40.0:
                continue
            h = math.radians(90.0 - t.person.getAngle(p))
            sp = t.person.getSpeed(p)
            vx, vy = sp * math.cos(h), sp * math.sin(h)
            out.append(cb.Obj(id=self.obj_id("person:" + p), cls=cb.CLS_PEDESTRIAN, x=ex, y=ey,
                              heading=((h - pose[2] + math.pi) % (2 * math.pi)) - math.pi,
                              vx=c * vx + s * vy, vy=-s * vx + c * vy, length=0.5, width=0.6))
        return out

    def _lights(self, pose, edge, rest, lanes):
        """One light per lane of the ego's edge with a signalized link toward the next route edge."""
        t = self.t
        out = []
        if edge.startswith(":"):
            return out
        nxt = t.vehicle.getNextTLS(self.ego)
        if not nxt:
            return out
        tls, _, dist, _ = nxt[0]
        if tls not in self.links:
            self.links[tls] = t.trafficlight.getControlledLinks(tls)
        state = t.trafficlight.getRedYellowGreenState(tls)
        x_line = dist + 0.5 * pose[3]
        nxt_edge = rest[0] if rest else None
        by_id = {ln.id: ln for ln in lanes}
        for sumo_lane, lid in self.lane_ids.items():
            if lid not in by_id or not sumo_lane.startswith(edge + "_"):
                continue
            st = None
            for idx, group in enumerate(self.links[tls]):
                for (frm, to, _via) in group:
                    if frm == sumo_lane and (nxt_edge is None or to.rsplit("_", 1)[0] == nxt_edge):
                        st = _light(state[idx]) if idx < len(state) else cb.LIGHT_UNKNOWN
                        break
                if st is not None:
                    break
            if st is not None:
                out.append((lid, st, x_line))
        return out

    def _crosswalks(self, pose, ego_lane=None, ego_width=1.8):
        """Crossings ahead on the ego's path, as boxes in the ego frame."""
        out = []
        for (_cid, shape, w) in self.crossings:
            pts = [self.to_ego(pose, x, y) for (x, y) in shape]
            xs = [p[0] for p in pts]
            ys = [p[1] for p in pts]
            # The crossing's area: its centre line (kerb to kerb) widened by half its width along
            # the ego's x axis; pedestrians waiting on the walking areas beyond the kerbs are
            # objects, not on the crossing.
            xn, xf = min(xs) - 0.5 * w, max(xs) + 0.5 * w
            if xf < 0.0 or xn > 60.0 or min(ys) - 0.5 * w > 4.0 or max(ys) + 0.5 * w < -4.0:
                continue  # not near the path: the sampling below is not needed
            yr, yl = min(ys) + 0.25, max(ys) - 0.25
            # Where the ego's body (half its width plus 0.3 m around its lane's centre line) meets
            # the crossing's area, if it does.
            near = _corridor_entry(pts, w, ego_lane, 0.5 * ego_width + 0.3) if ego_lane is not None else None
            across = yl > yr and (xf - xn) <= (yl - yr) * 1.5
            if not across:
                # Along the ego's heading: a sidewalk link beside the path, unless the path (a
                # turn) runs onto it; then its box is that of its whole area.
                if near is None:
                    continue
                yr = min(ys) - 0.5 * w
                yl = max(ys) + 0.5 * w
            if xf < 0.0 or xn > 60.0 or yr > 4.0 or yl < -4.0:
                continue
            if near is not None:
                # A crossing at an angle to the ego (while it turns) has a box that begins well
                # before the ego's path reaches it, and the planner takes a crossing whose box
                # begins behind its front bumper as one it is already on. The box begins where
                # the ego's path meets its area; its far end and its width stay those of the
                # whole crossing (whoever is on it).
                xn = max(xn, near)
            elif ego_lane is not None:
                continue  # not on the ego's path
            out.append((xn, xf, yr, yl))
        out.sort(key=lambda q: q[0])
        return out[:cb.MAX_CROSSWALKS]


def _corridor_entry(pts, width: float, lane, half: float) -> float | None:
    """Smallest ego-frame x of a crossing's area (centre line pts widened by half its width)
    within `half` of the lane's centre line, or None if the area does not come that close."""
    c = lane.c
    best = None
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        seg = math.hypot(x1 - x0, y1 - y0)
        if seg <= 1e-9:
            continue
        nx, ny = -(y1 - y0) / seg, (x1 - x0) / seg
        n_along = max(1, int(seg / 0.4))
        for i in range(n_along + 1):
            px, py = x0 + (x1 - x0) * i / n_along, y0 + (y1 - y0) * i / n_along
            for j in range(7):
                u = width * (j / 6.0 - 0.5)
                x, y = px + u * nx, py + u * ny
                t = min(max(x, lane.x_start), lane.x_end)
                yc = c[0] + t * (c[1] + t * (c[2] + t * c[3]))
                if abs(y - yc) <= half and (best is None or x < best):
                    best = x
    return best


def _local_window(pts, max_deg: float):
    """Ego-frame centre-line samples around the ego (nearest sample outward) while the line runs
    within max_deg of the ego's x axis and x keeps increasing forward: the part of a turning
    lane that a polynomial y(x) can describe."""
    if len(pts) < 2:
        return [(0.0, 0.0), (1.0, 0.0)]
    k0 = min(range(len(pts)), key=lambda k: pts[k][0] ** 2 + pts[k][1] ** 2)
    lim = math.tan(math.radians(max_deg))
    out = [pts[k0]]
    for a, b in zip(pts[k0:], pts[k0 + 1:]):
        dx, dy = b[0] - a[0], b[1] - a[1]
        if dx <= 1e-3 or abs(dy) > lim * dx or b[0] > VIEW_M:
            break
        out.append(b)
    for b, a in zip(reversed(pts[:k0]), reversed(pts[1:k0 + 1])):
        dx, dy = a[0] - b[0], a[1] - b[1]
        if dx <= 1e-3 or abs(dy) > lim * dx or b[0] < -40.0:
            break
        out.insert(0, b)
    if len(out) < 2:
        out = [(0.0, pts[k0][1]), (1.0, pts[k0][1])]
    return out


def _until_turn(pts, max_deg: float):
    """The polyline up to where its direction has turned max_deg from its first segment."""
    if len(pts) < 3:
        return pts
    h0 = math.atan2(pts[1][1] - pts[0][1], pts[1][0] - pts[0][0])
    out = [pts[0], pts[1]]
    for a, b in zip(pts[1:], pts[2:]):
        h = math.atan2(b[1] - a[1], b[0] - a[0])
        if abs(((h - h0 + math.pi) % (2 * math.pi)) - math.pi) > math.radians(max_deg):
            break
        out.append(b)
    return out


def _in_strip(px, py, ax, ay, bx, by, half: float) -> bool:
    """(px, py) lies on the strip along the segment a-b (between its ends), within half of it."""
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    if L2 <= 0:
        return False
    u = ((px - ax) * dx + (py - ay) * dy) / L2
    if u < 0.0 or u > 1.0:
        return False
    return abs((px - ax) * dy - (py - ay) * dx) / math.sqrt(L2) < half


def run(kind: str, seed: int, driver: str, planner: cb.Planner | None = None, workdir: Path | None = None,
        ego_depart_s: float = 40.0, max_ego_s: float = 240.0, use_traci: bool = False, recorder=None) -> dict:
    """One run with the ego driven by 'cormp' (needs planner) or SUMO's default driver ('sumo')."""
    import sumolib
    if use_traci:
        import traci
    else:
        import libsumo as traci
    tmp = None
    if workdir is None:
        tmp = tempfile.TemporaryDirectory(prefix=f"cormp-sumo-{kind}-")
        workdir = Path(tmp.name)
    scn = generate(kind, seed, Path(workdir) / f"{kind}-{seed}")
    src, dst = ego_route(scn, seed)
    net = sumolib.net.readNet(str(scn["net"]), withInternal=True, withPedestrianConnections=True)
    traci.start(_sumo_cmd(scn, seed))
    m = {"kind": kind, "seed": seed, "driver": driver, "steps": 0, "collision": 0, "red_light": 0,
         "crosswalk": 0, "speeding": 0, "speeding_steps": 0, "speed_sum": 0.0, "dist_m": 0.0, "stops": 0,
         "arrived": 0, "stopped_at_red": 0, "lane_changes": 0, "fallbacks": 0, "rejected_inputs": 0,
         "decisions": {k: 0 for k in cb.MANEUVERS}}
    try:
        ego = "ego"
        traci.vehicletype.copy("DEFAULT_VEHTYPE", EGO_TYPE)
        # Same vehicle for both drivers: cormp's hard bounds as its limits, no speed deviation.
        traci.vehicletype.setAccel(EGO_TYPE, 4.0)
        traci.vehicletype.setDecel(EGO_TYPE, 6.0)
        traci.vehicletype.setEmergencyDecel(EGO_TYPE, 9.0)
        traci.vehicletype.setSpeedFactor(EGO_TYPE, 1.0)
        traci.vehicletype.setSpeedDeviation(EGO_TYPE, 0.0)
        traci.vehicletype.setColor(EGO_TYPE, (255, 0, 0, 255))
        r = traci.simulation.findRoute(src, dst)
        traci.route.add("ego_route", list(r.edges))
        while traci.simulation.getTime() < ego_depart_s - 1e-6:
            traci.simulationStep()
        traci.vehicle.add(ego, "ego_route", typeID=EGO_TYPE, depart="now", departLane="best",
                          departSpeed="0")
        traci.simulationStep()
        if ego not in traci.vehicle.getIDList():
            for _ in range(200):
                traci.simulationStep()
                if ego in traci.vehicle.getIDList():
                    break
        if ego not in traci.vehicle.getIDList():
            raise RuntimeError("the ego could not be inserted")
        if driver == "cormp":
            if planner is None:
                raise ValueError("cormp driver needs a planner")
            planner.reset()
            # SUMO completes every lane change it has begun (there is no abort of a change under way):
            # the core is told so, and plans no abort it would not execute.
            planner.set_param("lc_abortable", 0.0)
            traci.vehicle.setSpeedMode(ego, SPEED_MODE_CORMP)
            traci.vehicle.setLaneChangeMode(ego, LC_MODE_CORMP)
        scene = SumoScene(traci, net, ego)
        rec_enc = cb.Encoder(cb.import_types(cb.build_dir())) if recorder is not None else None
        t0 = traci.simulation.getTime()
        moving = False
        speeding = False
        last_tls = None  # (tls id, state char, distance) of the previous step
        on_cross = set()
        hit = set()
        prev_lane_edge = None
        for step in range(int(max_ego_s / STEP_S)):
            if ego not in traci.vehicle.getIDList():
                break
            utime = EPOCH_US + int(round((traci.simulation.getTime() - t0) * 1e6))
            p = None
            if driver == "cormp" or recorder is not None:
                p = scene.perception(utime)
            if recorder is not None:
                for ch, data in rec_enc.encode(p):
                    recorder(cb.CHANNELS[ch], utime, data)
            if driver == "cormp":
                planner.feed(p, utime)
                man, _ = planner.step(utime)
                m["decisions"][cb.MANEUVERS[man.maneuver]] += 1
                m["fallbacks"] += int(man.fallback != 0)
                v = traci.vehicle.getSpeed(ego)
                traci.vehicle.setSpeed(ego, max(0.0, v + man.accel_cmd_mps2 * STEP_S))
                if not traci.vehicle.getRoadID(ego).startswith(":"):
                    idx = traci.vehicle.getLaneIndex(ego)
                    want = idx + int(man.target_lane_rel)
                    n = traci.edge.getLaneNumber(traci.vehicle.getRoadID(ego))
                    if want != idx and 0 <= want < n:
                        traci.vehicle.changeLane(ego, want, 1.0)
            # Metrics on the state before the step, and the transition it makes.
            nxt = traci.vehicle.getNextTLS(ego)
            cur_tls = (nxt[0][0], nxt[0][3], nxt[0][2]) if nxt else None
            traci.simulationStep()
            m["steps"] += 1
            for col in traci.simulation.getCollisions():
                if ego in (col.collider, col.victim):
                    # With collision.action "warn" an overlap persists: count each partner once.
                    other = col.victim if col.collider == ego else col.collider
                    if other not in hit:
                        hit.add(other)
                        m["collision"] += 1
                        m.setdefault("collision_log", []).append(
                            (round(traci.simulation.getTime() - t0, 1), other, col.type,
                             round(traci.vehicle.getSpeed(ego), 1)))
            if ego not in traci.vehicle.getIDList():
                m["arrived"] = int(ego in traci.simulation.getArrivedIDList())
                break
            v = traci.vehicle.getSpeed(ego)
            m["speed_sum"] += v
            m["dist_m"] += v * STEP_S
            if v > 2.0:
                moving = True
            elif v < 0.1 and moving:
                m["stops"] += 1
                moving = False
                if cur_tls is not None and cur_tls[1] in "rR" and cur_tls[2] < 30.0:
                    m["stopped_at_red"] += 1
            # Speed limits of the roads; inside junctions SUMO's lane speeds are curve speeds, not limits.
            lane = traci.vehicle.getLaneID(ego)
            over = (not lane.startswith(":")) and v > traci.lane.getMaxSpeed(lane) + 0.3
            if over and not speeding:
                m["speeding"] += 1
            m["speeding_steps"] += int(over)
            speeding = over
            # Red light: the signal the ego was approaching is no longer ahead (the stop line was
            # crossed during this step) and it was red when the step began.
            nxt2 = traci.vehicle.getNextTLS(ego)
            passed = cur_tls is not None and (not nxt2 or nxt2[0][0] != cur_tls[0] or nxt2[0][2] > cur_tls[2] + 1.0)
            if passed and cur_tls[1] in "rR":
                m["red_light"] += 1
            last_tls = cur_tls
            # Crosswalk: the ego's front edge (bumper centre or either front corner) enters a
            # crossing's area (the strip along its centre line, kerb to kerb, half its width to each
            # side) on which a pedestrian walks. The corners and not a tolerance around the bumper
            # centre: a stop line lies on the near edge of its crossing, and a car standing 0.5 m
            # before the line has entered nothing; nor has a corner beside the kerb end of a crossing.
            fx, fy = traci.vehicle.getPosition(ego)
            fh = math.radians(90.0 - traci.vehicle.getAngle(ego))
            hw = 0.5 * traci.vehicle.getWidth(ego)
            front = [(fx, fy), (fx - hw * math.sin(fh), fy + hw * math.cos(fh)),
                     (fx + hw * math.sin(fh), fy - hw * math.cos(fh))]
            now_on = set()
            for (cid, shape, w) in scene.crossings:
                if any(_in_strip(px, py, *shape[k], *shape[k + 1], 0.5 * w)
                       for (px, py) in front for k in range(len(shape) - 1)):
                    now_on.add(cid)
            for cid in now_on - on_cross:
                peds = [q for q in traci.edge.getLastStepPersonIDs(cid)] if hasattr(traci.edge, "getLastStepPersonIDs") else []
                if peds:
                    m["crosswalk"] += 1
                    m.setdefault("crosswalk_log", []).append(
                        (round(traci.simulation.getTime() - t0, 1), cid, len(peds),
                         round(traci.vehicle.getSpeed(ego), 1)))
            on_cross = now_on
            le = (traci.vehicle.getRoadID(ego), traci.vehicle.getLaneIndex(ego))
            if prev_lane_edge is not None and le[0] == prev_lane_edge[0] and le[1] != prev_lane_edge[1] \
                    and not le[0].startswith(":"):
                m["lane_changes"] += 1
            prev_lane_edge = le
        m["time_s"] = m["steps"] * STEP_S
        if planner is not None and driver == "cormp":
            m["rejected_inputs"] = sum(planner.counters()["rejected"].values())
        _ = last_tls
    finally:
        traci.close()
        if tmp is not None:
            tmp.cleanup()
    return m


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description="Generate a SUMO scenario into a folder (for a look in sumo-gui).")
    ap.add_argument("kind", choices=["urban", "highway"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path(os.getcwd()) / "sumo-scenario")
    a = ap.parse_args()
    s = generate(a.kind, a.seed, a.out)
    print(s["net"], *s["routes"])
