#!/usr/bin/env python3
"""Deterministic synthetic drives as LCM logs of the cormp types (the project's own scenario generator).

  gen_drives.py highway [-o logs/highway.lcmlog] [--seconds 80] [--rate 5] [--vehicles 60] [--seed 4]
  gen_drives.py urban   [-o logs/urban.lcmlog]   [--seconds 40]  [--rate 5] [--seed 1]
  gen_drives.py all     (both, into logs/)

highway: a straight 4-lane motorway (a 2 km ring, so the traffic never thins out), 65 mph limit,
  cars and trucks driven by IDM (Treiber: a 1.5 m/s^2, b 2 m/s^2, T 1.5 s, s0 2 m) with MOBIL lane
  changes (politeness 0.3, a_th 0.2 m/s^2, b_safe 4 m/s^2, keep-right bias 0.2 m/s^2, 4 s lane
  change, 8 s between changes). The recorded driver (the ego) is one of them, with a higher desired
  speed, so it overtakes and changes lanes a few times.
urban: a 2-lane street (50 km/h) with an oncoming lane, a traffic light that is red for the first
  17 s and then green, and a crosswalk that a pedestrian crosses after the lead car has passed;
  the ego stops at the light behind the lead car, then yields to the pedestrian.

Physics runs at 10 Hz; the perception is recorded at --rate Hz (default 5 Hz, which keeps both shipped
logs, with the simulators' recorded drives beside them, under 5 MB: an objects message is 4.9 kB
whatever the object count). Every channel of a record
step has the same utime; CORMP_ROUTE (valid = 0) is written at 1 Hz. Same arguments, same bytes.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "convert"))
import cormp_lcm as cl  # noqa: E402

DT = 0.1
UTIME_BASE = 1_000_000
MPH = 0.44704


def idm(v, v0, gap, dv, a=1.5, b=2.0, T=1.5, s0=2.0):
    """IDM acceleration; gap to the leader's rear (inf if none), dv = v - v_leader."""
    v0 = np.maximum(v0, 0.1)
    s_star = s0 + np.maximum(0.0, v * T + v * dv / (2.0 * math.sqrt(a * b)))
    gap = np.maximum(gap, 0.1)
    return a * (1.0 - (v / v0) ** 4 - (s_star / gap) ** 2)


def smooth(tau):
    tau = min(max(tau, 0.0), 1.0)
    return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau)


def smooth_d(tau):
    if tau <= 0.0 or tau >= 1.0:
        return 0.0
    return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau)


class Recorder:
    """Writes one record step of the ego's perception."""

    def __init__(self, path, max_objects=cl.MAX_OBJECTS):
        self.t = cl.load_types()
        self.log = cl.LogWriter(path)
        self.max_objects = max_objects
        self.last_route_utime = None

    def step(self, utime, ego, objects, lanes, lights=(), crosswalks=()):
        t = self.t
        e = t.ego_msg_t()
        for k, v in ego.items():
            setattr(e, k, float(v))
        om = t.objects_msg_t()
        objects = sorted(objects, key=lambda o: (math.hypot(o["x_m"], o["y_m"]), o["id"]))
        om.n_obj = min(len(objects), self.max_objects)
        for q, o in enumerate(objects[:om.n_obj]):
            m = om.obj[q]
            m.id, m.cls = int(o["id"]), int(o["cls"])
            for k in ("x_m", "y_m", "heading_rad", "vx_mps", "vy_mps", "length_m", "width_m"):
                setattr(m, k, float(o[k]))
            m.exist_prob = 1.0
            m.pos_std_m = 0.1
        rm = t.road_msg_t()
        rm.n_lane = len(lanes)
        for q, ln in enumerate(lanes):
            m = rm.lane[q]
            m.id, m.rel_index = int(ln["id"]), int(ln["rel"])
            m.c = [float(c) for c in ln["c"]]
            m.x_start_m, m.x_end_m, m.width_m = float(ln["x_start"]), float(ln["x_end"]), float(ln["width"])
            m.mark_left, m.mark_right = int(ln["mark_left"]), int(ln["mark_right"])
            m.speed_limit_mps = float(ln["limit"])
            m.type, m.restricted = 0, 0
        sm = t.signals_msg_t()
        sm.n_light = len(lights)
        for q, li in enumerate(lights):
            sm.light[q].lane_id, sm.light[q].state, sm.light[q].stop_line_x_m = int(li[0]), int(li[1]), float(li[2])
        sm.n_crosswalk = len(crosswalks)
        for q, cw in enumerate(crosswalks):
            m = sm.crosswalk[q]
            m.x_near_m, m.x_far_m, m.y_right_m, m.y_left_m = (float(v) for v in cw)
        self.log.write(cl.CH_EGO, e, utime)
        self.log.write(cl.CH_OBJECTS, om, utime)
        self.log.write(cl.CH_ROAD, rm, utime)
        self.log.write(cl.CH_SIGNALS, sm, utime)
        if self.last_route_utime is None or utime - self.last_route_utime >= 1_000_000:
            r = t.route_msg_t()
            r.valid, r.ap_lane_rel, r.dist_to_required_m = 0, 0, 0.0
            self.log.write(cl.CH_ROUTE, r, utime)
            self.last_route_utime = utime

    def close(self):
        self.log.close()


def straight_lane(lane_y, ego_y, psi, **kw):
    """A straight lane at world y = lane_y seen from an ego at ego_y with heading psi (road along x)."""
    c0 = (lane_y - ego_y) / math.cos(psi)
    return dict(c=[c0, -math.tan(psi), 0.0, 0.0], **kw)


def to_ego(dx, dy, vx, vy, psi_o, psi_e):
    c, s = math.cos(psi_e), math.sin(psi_e)
    return dict(x_m=dx * c + dy * s, y_m=-dx * s + dy * c, vx_mps=vx * c + vy * s, vy_mps=-vx * s + vy * c,
                heading_rad=math.atan2(math.sin(psi_o - psi_e), math.cos(psi_o - psi_e)))


# ---------------------------------------------------------------------------------------------
# Highway
# ---------------------------------------------------------------------------------------------
class Highway:
    N_LANES = 4
    W = 3.6
    RING = 2000.0
    LIMIT = 65 * MPH
    LC_TIME = 4.0
    LC_DWELL = 8.0
    P_OTHERS, P_EGO = 0.3, 0.2
    A_TH, B_SAFE, BIAS_RIGHT = 0.2, 4.0, 0.2

    def __init__(self, n_vehicles=60, seed=1):
        rng = np.random.default_rng(seed)
        n = n_vehicles
        self.n = n
        truck = rng.random(n) < 0.15
        truck[0] = False
        self.cls = np.where(truck, cl.CLS_TRUCK, cl.CLS_CAR)
        self.length = np.where(truck, rng.uniform(12.0, 16.5, n), rng.uniform(4.2, 5.2, n))
        self.width = np.where(truck, 2.5, rng.uniform(1.75, 1.95, n))
        self.v0 = np.where(truck, rng.uniform(21.0, 24.0, n), np.clip(rng.normal(27.0, 3.0, n), 21.0, 33.0))
        self.v0[0] = 32.0
        self.T = np.where(truck, 1.8, np.clip(rng.normal(1.4, 0.2, n), 1.0, 2.0))
        self.T[0] = 1.3
        order = rng.permutation(n)
        self.s = (np.arange(n)[order] * self.RING / n + rng.uniform(-3, 3, n)) % self.RING
        self.lane = rng.integers(0, self.N_LANES, n)
        # trucks keep to the two right lanes
        self.lane = np.where(truck, np.minimum(self.lane, 1), self.lane)
        self.v = self.v0 * 0.9
        self.from_lane = self.lane.copy()
        self.lc_t0 = np.full(n, -1e9)
        self.last_lc = np.full(n, -1e9)
        self.y = self.lane * self.W
        self.vy = np.zeros(n)
        self.odom = self.s.copy()
        self.t = 0.0
        self.next_mobil = rng.uniform(0.0, 1.0, n)
        self.ego_changes = []

    def occupied(self):
        """(n, lanes) bool: the lanes each vehicle occupies (both during a lane change)."""
        occ = np.zeros((self.n, self.N_LANES), dtype=bool)
        occ[np.arange(self.n), self.lane] = True
        occ[np.arange(self.n), self.from_lane] = True
        return occ

    def dx(self):
        d = self.s[None, :] - self.s[:, None]  # d[i, j]: j ahead of i
        return (d + self.RING / 2) % self.RING - self.RING / 2

    def leader_in(self, i, lane, dx, occ, exclude=-1):
        """(gap, v_leader, index) of the nearest vehicle ahead of i occupying `lane`."""
        m = occ[:, lane] & (dx[i] > 0)
        m[i] = False
        if exclude >= 0:
            m[exclude] = False
        if not m.any():
            return math.inf, 0.0, -1
        j = int(np.argmin(np.where(m, dx[i], np.inf)))
        return float(dx[i, j] - (self.length[i] + self.length[j]) / 2), float(self.v[j]), j

    def follower_in(self, i, lane, dx, occ, exclude=-1):
        m = occ[:, lane] & (dx[i] < 0)
        m[i] = False
        if exclude >= 0:
            m[exclude] = False
        if not m.any():
            return -1
        return int(np.argmax(np.where(m, dx[i], -np.inf)))

    def acc_of(self, i, gap, v_lead):
        return float(idm(np.array([self.v[i]]), np.array([self.v0[i]]), np.array([gap]),
                         np.array([self.v[i] - v_lead]), T=float(self.T[i]))[0])

    def step(self):
        n = self.n
        dx = self.dx()
        occ = self.occupied()
        # own leader: nearest ahead sharing any occupied lane
        share = (occ.astype(np.int8) @ occ.T.astype(np.int8)) > 0
        ahead = share & (dx > 0)
        np.fill_diagonal(ahead, False)
        dist = np.where(ahead, dx, np.inf)
        j = np.argmin(dist, axis=1)
        has = np.isfinite(dist[np.arange(n), j])
        gap = np.where(has, dist[np.arange(n), j] - (self.length + self.length[j]) / 2, np.inf)
        dv = np.where(has, self.v - self.v[j], 0.0)
        a = idm(self.v, np.minimum(self.v0, 1.15 * self.LIMIT), gap, dv, T=self.T)
        a = np.clip(a, -8.0, 2.0)
        # MOBIL decisions, about once a second per vehicle
        for i in range(n):
            if self.t < self.next_mobil[i]:
                continue
            self.next_mobil[i] += 1.0
            changing = self.t - self.lc_t0[i] < self.LC_TIME
            if changing or self.t - self.last_lc[i] < self.LC_DWELL:
                continue
            cur = int(self.lane[i])
            p = self.P_EGO if i == 0 else self.P_OTHERS
            best, best_gain = None, 0.0
            for k in (cur + 1, cur - 1):
                if k < 0 or k >= self.N_LANES or (self.cls[i] == cl.CLS_TRUCK and k > 1):
                    continue
                g_new, v_new, _ = self.leader_in(i, k, dx, occ)
                a_self_new = self.acc_of(i, g_new, v_new)
                f_new = self.follower_in(i, k, dx, occ)
                if f_new >= 0:
                    gap_f = -dx[i, f_new] - (self.length[i] + self.length[f_new]) / 2
                    if gap_f < 2.0:
                        continue
                    a_f_new = self.acc_of(f_new, gap_f, self.v[i])
                    if a_f_new < -self.B_SAFE:
                        continue
                    g_f_old, v_f_old, _ = self.leader_in(f_new, k, dx, occ)
                    d_new_f = a_f_new - self.acc_of(f_new, g_f_old, v_f_old)
                else:
                    d_new_f = 0.0
                if g_new < 2.0:
                    continue
                f_old = self.follower_in(i, cur, dx, occ)
                if f_old >= 0:
                    g_o, v_o, _ = self.leader_in(f_old, cur, dx, occ)
                    g_o2, v_o2, _ = self.leader_in(f_old, cur, dx, occ, exclude=i)
                    d_old_f = self.acc_of(f_old, g_o2, v_o2) - self.acc_of(f_old, g_o, v_o)
                else:
                    d_old_f = 0.0
                bias = self.BIAS_RIGHT if k < cur else -self.BIAS_RIGHT
                gain = a_self_new - float(a[i]) + p * (d_new_f + d_old_f) + bias
                if gain > self.A_TH and gain > best_gain:
                    best, best_gain = k, gain
            if best is not None:
                self.from_lane[i] = cur
                self.lane[i] = best
                self.lc_t0[i] = self.t
                self.last_lc[i] = self.t
        # integrate
        self.v = np.maximum(0.0, self.v + a * DT)
        self.acc = a
        self.s = (self.s + self.v * DT) % self.RING
        self.odom = self.odom + self.v * DT
        self.t += DT
        for i in range(n):
            tau = (self.t - self.lc_t0[i]) / self.LC_TIME
            y0, y1 = self.from_lane[i] * self.W, self.lane[i] * self.W
            self.y[i] = y0 + (y1 - y0) * smooth(tau)
            self.vy[i] = (y1 - y0) * smooth_d(tau) / self.LC_TIME
            if tau >= 1.0:
                self.from_lane[i] = self.lane[i]

    def record(self, rec: Recorder, utime, prev_psi, rate):
        e = 0
        v, vy = float(self.v[e]), float(self.vy[e])
        psi = math.atan2(vy, max(v, 0.1))
        ye = float(self.y[e])
        lane_idx = int(min(max(round(ye / self.W), 0), self.N_LANES - 1))
        yaw_rate = 0.0 if prev_psi is None else (psi - prev_psi) * rate
        ego = dict(speed_mps=v, accel_mps2=float(self.acc[e]), yaw_rate_rps=yaw_rate,
                   lat_offset_m=ye - lane_idx * self.W, heading_rad=psi, length_m=float(self.length[e]),
                   width_m=float(self.width[e]), odom_x_m=float(self.odom[e]), odom_y_m=ye, odom_yaw_rad=psi)
        dx = self.dx()[e]
        objs = []
        for j in range(1, self.n):
            if abs(dx[j]) > 200.0:
                continue
            psi_j = math.atan2(float(self.vy[j]), max(float(self.v[j]), 0.1))
            o = to_ego(float(dx[j]), float(self.y[j]) - ye, float(self.v[j]), float(self.vy[j]), psi_j, psi)
            o.update(id=j, cls=int(self.cls[j]), length_m=float(self.length[j]), width_m=float(self.width[j]))
            objs.append(o)
        lanes = []
        for k in range(self.N_LANES):
            lanes.append(straight_lane(k * self.W, ye, psi, id=101 + k, rel=k - lane_idx, x_start=-60.0,
                                       x_end=250.0, width=self.W,
                                       mark_left=cl.MARK_ROAD_EDGE if k == self.N_LANES - 1 else cl.MARK_DASHED,
                                       mark_right=cl.MARK_ROAD_EDGE if k == 0 else cl.MARK_DASHED,
                                       limit=self.LIMIT))
        lanes.sort(key=lambda ln: (abs(ln["rel"]), -ln["rel"]))
        rec.step(utime, ego, objs, lanes)
        return psi, 101 + lane_idx



def gen_highway(out, seconds=80.0, rate=5.0, vehicles=60, seed=4, warmup=60.0, max_objects=64):
    sim = Highway(vehicles, seed)
    while sim.t < warmup - 1e-9:
        sim.step()
    rec = Recorder(out, max_objects)
    every = max(1, int(round(1.0 / (rate * DT))))
    steps = int(round(seconds / DT))
    prev_psi, lanes_seen = None, []
    for k in range(steps):
        sim.step()
        if k % every == 0:
            utime = UTIME_BASE + int(round(k * DT * 1e6))
            prev_psi, lid = sim.record(rec, utime, prev_psi, rate)
            lanes_seen.append(lid)
    rec.close()
    changes = [(a, b) for a, b in zip(lanes_seen, lanes_seen[1:]) if a != b]
    return dict(events=rec.log.events, lane_changes_left=sum(1 for a, b in changes if b > a),
                lane_changes_right=sum(1 for a, b in changes if b < a))


# ---------------------------------------------------------------------------------------------
# Urban
# ---------------------------------------------------------------------------------------------
def gen_urban(out, seconds=40.0, rate=5.0, seed=1, green_at=17.0):
    rng = np.random.default_rng(seed)
    W, LIMIT = 3.3, 50 / 3.6
    STOP_X, CW_NEAR, CW_FAR = 120.0, 230.0, 234.0
    # same-direction vehicles: 0 is the ego (lane 0 = right); [s, lane, v, v0, length, width]
    veh = [[0.0, 0, 11.0, 13.9, 4.6, 1.85],      # ego
           [22.0, 0, 11.0, 13.0, 4.4, 1.8],       # lead car
           [-25.0, 0, 11.0, 13.5, 4.7, 1.85],     # follower
           [8.0, 1, 11.5, 13.5, 4.5, 1.8],
           [40.0, 1, 12.0, 13.0, 5.0, 1.9]]
    for v in veh[1:]:
        v[0] += float(rng.uniform(-1.0, 1.0))
    veh = np.array(veh, dtype=float)
    n = len(veh)
    s, lane, v, v0, L, Wd = (veh[:, i].copy() for i in range(6))
    acc = np.zeros(n)
    odom0 = 0.0
    oncoming = [[300.0 + 35.0 * i + float(rng.uniform(-3, 3)), 12.0] for i in range(4)]
    ped = dict(y=-4.5, vy=0.0, started=False, x=(CW_NEAR + CW_FAR) / 2)
    rec = Recorder(out)
    every = max(1, int(round(1.0 / (rate * DT))))
    steps = int(round(seconds / DT))
    t = 0.0
    prev_psi = 0.0
    for k in range(steps):
        red = t < green_at
        # the pedestrian steps onto the crosswalk behind the lead car, the ego 36 m before it
        if not ped["started"] and s[1] - L[1] / 2 > CW_NEAR and CW_NEAR - (s[0] + L[0] / 2) < 36.0:
            ped["started"] = True
            ped["vy"] = 1.4
        # leaders
        a = np.zeros(n)
        for i in range(n):
            gaps = [math.inf]
            dvs = [0.0]
            for j in range(n):
                if j != i and lane[j] == lane[i] and s[j] > s[i]:
                    gaps.append(s[j] - s[i] - (L[i] + L[j]) / 2)
                    dvs.append(v[i] - v[j])
            q = int(np.argmin(gaps))
            g, dv = gaps[q], dvs[q]
            front = s[i] + L[i] / 2
            # red light: a virtual standing vehicle at the stop line if it can still stop
            if red and front < STOP_X + 0.5 and (STOP_X - front) > v[i] ** 2 / (2 * 5.0) - 1.0:
                if STOP_X - front - 0.5 < g:
                    g, dv = STOP_X - front - 0.5, v[i]
            # pedestrian on or about to be on the vehicle's lane: stop before the crosswalk
            ly = lane[i] * W
            if ped["started"] and ly - W / 2 - 2.0 < ped["y"] < ly + W / 2 + 1.0 and front < CW_NEAR + 0.5:
                if CW_NEAR - front - 1.0 < g:
                    g, dv = CW_NEAR - front - 1.0, v[i]
            # the recorded driver approaches a crosswalk with a pedestrian at it slowly
            vmax = min(v0[i], LIMIT)
            if i == 0 and ped["y"] < ly + W / 2 + 1.0 and 0.0 < CW_NEAR - front < 80.0:
                vmax = min(vmax, 7.0 + 0.12 * max(0.0, CW_NEAR - front - 20.0))
            a[i] = float(idm(np.array([v[i]]), np.array([vmax]), np.array([g]), np.array([dv]),
                             a=1.5, b=2.0, T=1.2, s0=2.0)[0])
        a = np.clip(a, -6.0, 2.0)
        v = np.maximum(0.0, v + a * DT)
        v = np.where(v < 0.05, 0.0, v)
        acc = np.where(v > 0.0, a, 0.0)
        s = s + v * DT
        odom0 = s[0]
        for o in oncoming:
            o[0] -= o[1] * DT
        if ped["started"]:
            ped["y"] += ped["vy"] * DT
            if ped["y"] > 3 * W + 3.0:
                ped["vy"] = 0.0
        t += DT
        if k % every:
            continue
        utime = UTIME_BASE + int(round(k * DT * 1e6))
        psi = 0.0
        ego = dict(speed_mps=v[0], accel_mps2=acc[0], yaw_rate_rps=(psi - prev_psi) * rate,
                   lat_offset_m=0.0, heading_rad=0.0, length_m=L[0], width_m=Wd[0],
                   odom_x_m=odom0, odom_y_m=0.0, odom_yaw_rad=psi)
        prev_psi = psi
        objs = []
        for j in range(1, n):
            if abs(s[j] - s[0]) < 150:
                o = to_ego(s[j] - s[0], lane[j] * W, v[j], 0.0, 0.0, psi)
                o.update(id=j, cls=cl.CLS_CAR, length_m=L[j], width_m=Wd[j])
                objs.append(o)
        for q, (so, vo) in enumerate(oncoming):
            if abs(so - s[0]) < 150:
                o = to_ego(so - s[0], 2 * W, -vo, 0.0, math.pi, psi)
                o.update(id=20 + q, cls=cl.CLS_CAR, length_m=4.6, width_m=1.85)
                objs.append(o)
        if abs(ped["x"] - s[0]) < 150:
            o = to_ego(ped["x"] - s[0], ped["y"], 0.0, ped["vy"], math.pi / 2, psi)
            o.update(id=40, cls=cl.CLS_PEDESTRIAN, length_m=0.5, width_m=0.6)
            objs.append(o)
        lanes = [straight_lane(0.0, 0.0, psi, id=11, rel=0, x_start=-60.0, x_end=300.0, width=W,
                               mark_left=cl.MARK_DASHED, mark_right=cl.MARK_ROAD_EDGE, limit=LIMIT),
                 straight_lane(W, 0.0, psi, id=12, rel=1, x_start=-60.0, x_end=300.0, width=W,
                               mark_left=cl.MARK_DOUBLE, mark_right=cl.MARK_DASHED, limit=LIMIT)]
        lights = []
        xs = STOP_X - s[0]
        if -5.0 < xs < 150.0:
            st = cl.LIGHT_RED if red else cl.LIGHT_GREEN
            lights = [(11, st, xs), (12, st, xs)]
        cws = []
        if -10.0 < CW_FAR - s[0] and CW_NEAR - s[0] < 150.0:
            cws = [(CW_NEAR - s[0], CW_FAR - s[0], -W / 2 - 2.0, 2.5 * W + 2.0)]
        rec.step(utime, ego, objs, lanes, lights, cws)
    rec.close()
    return dict(events=rec.log.events)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=["highway", "urban", "all"])
    ap.add_argument("-o", "--out", help="output log (default logs/<what>.lcmlog)")
    ap.add_argument("--seconds", type=float, help="recorded duration (default highway 80, urban 40)")
    ap.add_argument("--rate", type=float, default=5.0, help="perception rate, Hz (default 5)")
    ap.add_argument("--vehicles", type=int, default=60, help="highway: vehicles on the ring")
    ap.add_argument("--max-objects", type=int, default=64, help="highway: objects per message, nearest first")
    ap.add_argument("--seed", type=int, help="random seed (default highway 4, urban 1)")
    a = ap.parse_args(argv)
    if a.rate <= 0 or a.rate > 10:
        ap.error("--rate must be in (0, 10] Hz (physics runs at 10 Hz)")
    if a.max_objects < 0 or a.max_objects > cl.MAX_OBJECTS:
        ap.error(f"--max-objects must be in 0..{cl.MAX_OBJECTS}")
    logs = cl.REPO / "logs"
    if a.what in ("highway", "all"):
        out = a.out if a.out and a.what == "highway" else str(logs / "highway.lcmlog")
        r = gen_highway(out, a.seconds or 80.0, a.rate, a.vehicles, 4 if a.seed is None else a.seed,
                        max_objects=a.max_objects)
        print(f"{out}: {r['events']} events, {Path(out).stat().st_size} bytes, ego lane changes "
              f"left {r['lane_changes_left']} right {r['lane_changes_right']}")
    if a.what in ("urban", "all"):
        out = a.out if a.out and a.what == "urban" else str(logs / "urban.lcmlog")
        r = gen_urban(out, a.seconds or 40.0, a.rate, 1 if a.seed is None else a.seed)
        print(f"{out}: {r['events']} events, {Path(out).stat().st_size} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
