#!/usr/bin/env python3
"""Convert a CommonRoad scenario into LCM event logs of the cormp message types.

One recorded vehicle is the ego (the subject); every time step of its recording becomes one set of
CORMP_EGO, CORMP_OBJECTS, CORMP_ROAD, CORMP_SIGNALS and CORMP_ROUTE events with the same utime
(utime = 1 s + time_step * dt, seq per channel from 1).

  commonroad2lcm.py SCENARIO.xml --ego-id ID [-o OUT.lcmlog]
  commonroad2lcm.py SCENARIO.xml --all [-o OUTDIR] [--max-vehicles N]
  commonroad2lcm.py SCENARIO.xml --list

Beside each log a <log>.json records the subject and its lane changes as the converter detected them.

The recorded vehicle's lane: the lanelet that contains its centre (kept while it still does, so a
vehicle on a boundary does not flicker). Lanelets joined end to end with one predecessor and one
successor form one lane with one id (the id of its first lanelet). A lane change is a switch to a
neighbour lane (left/right adjacent, same direction), not to a successor, after which the vehicle
stays in the new lane for at least 1 s; shorter excursions are not lane changes and the lane stays the
old one. In CORMP_ROAD the lane with rel_index 0 is that lane, +1/+2... the adjacent same-direction
lanes to the left, -1/-2... to the right, so a lane change shows as the rel-0 id becoming the id the
+1 (left) or -1 (right) lane had one step before.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cormp_lcm as cl  # noqa: E402

MPH = 0.44704
US101_LIMIT = 65 * MPH      # 29.06 m/s
URBAN_LIMIT = 35 * MPH      # 15.65 m/s
UTIME_BASE = 1_000_000      # utime of time step 0
DWELL_S = 1.0               # a lane change counts when the vehicle stays >= 1 s in the new lane


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


# ---------------------------------------------------------------------------------------------
# Obstacles: per-step arrays
# ---------------------------------------------------------------------------------------------
@dataclass
class Track:
    oid: int
    cls: int
    length: float
    width: float
    steps: np.ndarray      # int time steps, consecutive
    pos: np.ndarray        # (n, 2)
    yaw: np.ndarray        # (n,)
    vel: np.ndarray        # (n,) speed along the heading

    def index(self, k: int) -> int:
        i = k - int(self.steps[0])
        return i if 0 <= i < len(self.steps) else -1


def _obstacle_class(obstacle_type) -> int:
    name = getattr(obstacle_type, "name", str(obstacle_type)).upper()
    return {
        "CAR": cl.CLS_CAR, "TAXI": cl.CLS_CAR, "PRIORITY_VEHICLE": cl.CLS_CAR,
        "TRUCK": cl.CLS_TRUCK, "BUS": cl.CLS_TRUCK, "TRAIN": cl.CLS_TRUCK,
        "MOTORCYCLE": cl.CLS_MOTORBIKE, "BICYCLE": cl.CLS_BICYCLE, "PEDESTRIAN": cl.CLS_PEDESTRIAN,
        "PARKED_VEHICLE": cl.CLS_STATIC, "CONSTRUCTION_ZONE": cl.CLS_STATIC,
        "ROAD_BOUNDARY": cl.CLS_STATIC, "BUILDING": cl.CLS_STATIC, "PILLAR": cl.CLS_STATIC,
        "MEDIAN_STRIP": cl.CLS_STATIC,
    }.get(name, cl.CLS_UNKNOWN)


def _shape_size(shape) -> tuple[float, float]:
    length = getattr(shape, "length", None)
    width = getattr(shape, "width", None)
    if length is None or width is None:
        radius = getattr(shape, "radius", None)
        if radius is not None:
            return 2.0 * radius, 2.0 * radius
        verts = getattr(shape, "vertices", None)
        if verts is not None and len(verts):
            ext = np.ptp(np.asarray(verts), axis=0)
            return float(max(ext)), float(min(ext))
        return 1.0, 1.0
    return float(length), float(width)


def _state_list(obstacle):
    states = [obstacle.initial_state]
    pred = getattr(obstacle, "prediction", None)
    traj = getattr(pred, "trajectory", None) if pred is not None else None
    if traj is not None:
        states += [s for s in traj.state_list if s.time_step > obstacle.initial_state.time_step]
    return states


def make_track(obstacle, dt: float, n_steps_static: int = 0) -> Track:
    states = _state_list(obstacle)
    steps = np.array([int(s.time_step) for s in states])
    pos = np.array([np.asarray(s.position, dtype=float) for s in states])
    yaw = np.array([float(getattr(s, "orientation", 0.0) or 0.0) for s in states])
    vel = [getattr(s, "velocity", None) for s in states]
    if any(v is None for v in vel):
        if len(states) > 1:
            d = np.gradient(pos, dt, axis=0)
            vel = np.hypot(d[:, 0], d[:, 1])
        else:
            vel = np.zeros(len(states))
    vel = np.asarray(vel, dtype=float)
    if n_steps_static > 0 and len(steps) == 1:   # static obstacle: present the whole scenario
        steps = np.arange(n_steps_static)
        pos = np.repeat(pos, n_steps_static, axis=0)
        yaw = np.repeat(yaw, n_steps_static)
        vel = np.zeros(n_steps_static)
    length, width = _shape_size(obstacle.obstacle_shape)
    shift = float(getattr(obstacle.obstacle_shape, "origin_x_shift", 0.0) or 0.0)
    if shift != 0.0:  # the state is given at an origin shifted from the footprint centre
        pos = pos - shift * np.stack([np.cos(yaw), np.sin(yaw)], axis=1)
    return Track(int(obstacle.obstacle_id), _obstacle_class(obstacle.obstacle_type), length, width,
                 steps, pos, yaw, vel)


# ---------------------------------------------------------------------------------------------
# Road network: lanes, neighbours, centre lines
# ---------------------------------------------------------------------------------------------
def _mark_from_line(line_marking) -> int | None:
    name = getattr(line_marking, "name", "UNKNOWN")
    if name in ("DASHED", "BROAD_DASHED", "DASHED_DASHED"):
        return cl.MARK_DASHED
    if name in ("SOLID", "BROAD_SOLID", "SOLID_DASHED", "DASHED_SOLID"):
        return cl.MARK_SOLID
    if name == "SOLID_SOLID":
        return cl.MARK_DOUBLE
    if name in ("CURB", "LOWERED_CURB"):
        return cl.MARK_ROAD_EDGE
    if name == "NO_MARKING":
        return cl.MARK_NONE
    return None  # unknown: derived from the neighbours


def _lane_type(lanelet) -> int | None:
    names = {getattr(t, "name", str(t)).upper() for t in (lanelet.lanelet_type or ())}
    if "SHOULDER" in names:
        return cl.LANE_SHOULDER
    if "BUS_LANE" in names or "BUS_STOP" in names:
        return cl.LANE_BUS
    if "ACCESS_RAMP" in names:
        return cl.LANE_ENTRY
    if "EXIT_RAMP" in names:
        return cl.LANE_EXIT
    if names & {"DRIVE_WAY", "HIGHWAY", "INTERSTATE", "URBAN", "COUNTRY", "MAIN_CARRIAGE_WAY",
                "INTERSECTION", "UNKNOWN"}:
        return cl.LANE_DRIVING
    return None


class Road:
    """The lanelet network with the derived lanes, neighbours and attributes."""

    def __init__(self, network, default_limit: float):
        self.net = network
        self.ll = {l.lanelet_id: l for l in network.lanelets}
        self.default_limit = default_limit
        ids = sorted(self.ll)
        # Same-direction neighbours, made symmetric (some maps give only one side).
        self.left: dict[int, int | None] = {i: None for i in ids}
        self.right: dict[int, int | None] = {i: None for i in ids}
        self.opp_left: dict[int, bool] = {i: False for i in ids}
        for i in ids:
            l = self.ll[i]
            if l.adj_left is not None and l.adj_left in self.ll:
                if l.adj_left_same_direction:
                    self.left[i] = l.adj_left
                else:
                    self.opp_left[i] = True
            if l.adj_right is not None and l.adj_right in self.ll and l.adj_right_same_direction:
                self.right[i] = l.adj_right
        for i in ids:
            if self.left[i] is not None and self.right[self.left[i]] is None:
                self.right[self.left[i]] = i
            if self.right[i] is not None and self.left[self.right[i]] is None:
                self.left[self.right[i]] = i
        # Lanes: chains of lanelets with a single link.
        self.succ = {i: [s for s in self.ll[i].successor if s in self.ll] for i in ids}
        self.pred = {i: [p for p in self.ll[i].predecessor if p in self.ll] for i in ids}
        self.lane: dict[int, int] = {}
        for i in ids:
            j, seen = i, {i}
            while len(self.pred[j]) == 1 and len(self.succ[self.pred[j][0]]) == 1 and self.pred[j][0] not in seen:
                j = self.pred[j][0]
                seen.add(j)
            self.lane[i] = j
        # Speed limits from MAX_SPEED signs (inherited along successors), else the default.
        self.has_signs = False
        own: dict[int, float] = {}
        signs = {s.traffic_sign_id: s for s in network.traffic_signs}
        for i in ids:
            for sid in sorted(self.ll[i].traffic_signs or ()):
                s = signs.get(sid)
                if s is None:
                    continue
                for e in s.traffic_sign_elements:
                    if "MAX_SPEED" in str(e.traffic_sign_element_id) and e.additional_values:
                        try:
                            own[i] = float(e.additional_values[0])
                            self.has_signs = True
                        except ValueError:
                            pass
        self.limit: dict[int, float] = {}
        for i in ids:
            j, seen = i, set()
            while j not in own and self.pred[j] and j not in seen:
                seen.add(j)
                j = min(self.pred[j])
            self.limit[i] = own.get(j, default_limit)
        self._type = {i: self._infer_type(i) for i in ids}
        self._poly_cache: dict[tuple, np.ndarray] = {}
        # Centre lines and cumulative lengths.
        self.centre = {i: np.asarray(self.ll[i].center_vertices, dtype=float) for i in ids}
        self.widths = {i: np.linalg.norm(np.asarray(self.ll[i].left_vertices, dtype=float) -
                                         np.asarray(self.ll[i].right_vertices, dtype=float), axis=1)
                       for i in ids}

    # -- attributes ------------------------------------------------------------------------
    def _infer_type(self, i: int) -> int:
        t = _lane_type(self.ll[i])
        if t is not None:
            return t
        # No type in the map: a lane that starts without neighbours and then joins the road is an
        # entry (acceleration) lane; one that leaves the road to run without neighbours an exit.
        if self.left[i] is None and self.right[i] is None:
            return cl.LANE_DRIVING
        if any(self.left[p] is None and self.right[p] is None for p in self.pred[i]):
            return cl.LANE_ENTRY
        if any(self.left[s] is None and self.right[s] is None for s in self.succ[i]):
            return cl.LANE_EXIT
        return cl.LANE_DRIVING

    def lane_type(self, i: int) -> int:
        t = self._type[i]
        if t == cl.LANE_DRIVING and self.left[i] is None and self.right[i] is None:
            # the ramp lanelet before it joins: same type as what it joins into
            for s in self.succ[i]:
                if self._type[s] in (cl.LANE_ENTRY, cl.LANE_EXIT):
                    return self._type[s]
            for p in self.pred[i]:
                if self._type[p] == cl.LANE_EXIT:
                    return cl.LANE_EXIT
        return t

    def restricted(self, i: int) -> int:
        """1 when a car may not enter lanelet i: shoulder, bus lane, restricted, sidewalk, bicycle
        lane, parking, or road users given without vehicles/cars."""
        l = self.ll[i]
        names = {getattr(t, "name", str(t)).upper() for t in (l.lanelet_type or ())}
        if names & {"SHOULDER", "BUS_LANE", "BUS_STOP", "RESTRICTED", "RESTRICTED_AREA", "SIDEWALK",
                    "BICYCLE_LANE", "PARKING", "BORDER", "CROSSWALK"}:
            return 1
        users = {getattr(u, "name", str(u)).upper() for u in (l.user_one_way or ())}
        if users and not users & {"VEHICLE", "CAR", "MOTORCYCLE", "TAXI", "PRIORITY_VEHICLE"}:
            return 1
        return 0

    def marks(self, i: int) -> tuple[int, int]:
        l = self.ll[i]
        ml = _mark_from_line(l.line_marking_left_vertices)
        mr = _mark_from_line(l.line_marking_right_vertices)
        if ml is None:
            ml = cl.MARK_DASHED if self.left[i] is not None else (
                cl.MARK_DOUBLE if self.opp_left[i] else cl.MARK_ROAD_EDGE)
        if mr is None:
            mr = cl.MARK_DASHED if self.right[i] is not None else cl.MARK_ROAD_EDGE
        return ml, mr

    # -- relations -------------------------------------------------------------------------
    def relation(self, a: int, b: int) -> str:
        """How lanelet b is reached from lanelet a: 'same', 'succ', 'left', 'right' or 'other'."""
        if a == b or self.lane[a] == self.lane[b]:
            return "same"
        if b in self.succ[a] or a in self.succ[b]:
            return "succ"
        near_a = [a] + self.succ[a] + self.pred[a]
        near_b = [b] + self.succ[b] + self.pred[b]
        lane_b = {self.lane[x] for x in near_b}
        lane_a = {self.lane[x] for x in near_a}
        if any(self.left[x] is not None and self.lane[self.left[x]] in lane_b for x in near_a) or \
                any(self.right[x] is not None and self.lane[self.right[x]] in lane_a for x in near_b):
            return "left"
        if any(self.right[x] is not None and self.lane[self.right[x]] in lane_b for x in near_a) or \
                any(self.left[x] is not None and self.lane[self.left[x]] in lane_a for x in near_b):
            return "right"
        return "other"

    def neighbour(self, i: int, side: str, p: np.ndarray) -> int | None:
        """The same-direction lanelet beside lanelet i at position p: i's own neighbour, else (near a
        lanelet boundary, where maps often leave the link out) the neighbour of its successor or
        predecessor when p lies beside that one."""
        adj = self.left if side == "left" else self.right
        if adj[i] is not None:
            return adj[i]
        best, best_d = None, math.inf
        for x in sorted(self.succ[i] + self.pred[i]):
            n = adj[x]
            # not a lanelet that i itself splits into or merges from (a turn pocket is a successor)
            if n is None or self.lane[n] == self.lane[i] or n in self.succ[i] or n in self.pred[i]:
                continue
            line, _, _ = self.polyline(n, 30.0, 30.0)
            off, _, s = project(line, p)
            total = float(np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)))
            if 0.0 < s < total and abs(off) < 2.0 * self.width_at(n, p) and abs(off) < best_d:
                best, best_d = n, abs(off)
        return best

    def _real_end(self, i: int) -> bool:
        """True when lanelet i ends and the road goes on beside it (a lane drop, not the map edge)."""
        return not self.succ[i] and any(n is not None and self.succ[n] for n in (self.left[i], self.right[i]))

    def _real_start(self, i: int) -> bool:
        return not self.pred[i] and any(n is not None and self.pred[n] for n in (self.left[i], self.right[i]))

    def _pick(self, options: list[int], ref_dir: np.ndarray, prefer: set[int], start: bool) -> int:
        for o in options:
            if o in prefer:
                return o
        best, best_cos = options[0], -2.0
        for o in sorted(options):
            c = self.centre[o]
            d = (c[min(2, len(c) - 1)] - c[0]) if start else (c[-1] - c[max(0, len(c) - 3)])
            n = np.linalg.norm(d)
            cos = float(np.dot(d, ref_dir) / n) if n > 0 else -1.0
            if cos > best_cos:
                best, best_cos = o, cos
        return best

    def polyline(self, i: int, ahead: float, behind: float, prefer: set[int] = frozenset()):
        """Centre line through lanelet i, its successors for `ahead` m and predecessors for `behind` m
        (the successors the ego visits when in `prefer`, else the straightest). Returns (points,
        real_start, real_end); a chain that stops at the map edge is extended straight."""
        key = (i, ahead, behind, frozenset(prefer))
        hit = self._poly_cache.get(key)
        if hit is None:
            hit = self._polyline(i, ahead, behind, prefer)
            self._poly_cache[key] = hit
        return hit

    def _polyline(self, i: int, ahead: float, behind: float, prefer):
        pts = [self.centre[i]]
        total = 0.0
        j, seen = i, {i}
        real_end = False
        while True:
            seg = self.centre[j]
            total += float(np.sum(np.linalg.norm(np.diff(seg, axis=0), axis=1)))
            if total >= ahead:
                break
            if not self.succ[j]:
                real_end = self._real_end(j)
                break
            d = seg[-1] - seg[max(0, len(seg) - 3)]
            nxt = self._pick(self.succ[j], d, prefer, start=True)
            if nxt in seen:
                break
            seen.add(nxt)
            pts.append(self.centre[nxt][1:] if np.allclose(self.centre[nxt][0], seg[-1]) else self.centre[nxt])
            j = nxt
        back, j = 0.0, i
        real_start = False
        while back < behind:
            if not self.pred[j]:
                real_start = self._real_start(j)
                break
            seg = self.centre[j]
            d = seg[min(2, len(seg) - 1)] - seg[0]
            prv = self._pick(self.pred[j], d, prefer, start=False)
            if prv in seen:
                break
            seen.add(prv)
            pc = self.centre[prv]
            pts.insert(0, pc[:-1] if np.allclose(pc[-1], seg[0]) else pc)
            back += float(np.sum(np.linalg.norm(np.diff(pc, axis=0), axis=1)))
            j = prv
        line = np.vstack(pts)
        # drop repeated points
        keep = np.concatenate([[True], np.linalg.norm(np.diff(line, axis=0), axis=1) > 1e-6])
        return line[keep], real_start, real_end

    def width_at(self, i: int, p: np.ndarray) -> float:
        c = self.centre[i]
        k = int(np.argmin(np.sum((c - p) ** 2, axis=1)))
        return float(self.widths[i][min(k, len(self.widths[i]) - 1)])


def project(line: np.ndarray, p: np.ndarray):
    """Project point p on polyline: (signed lateral offset + left, heading of the segment, s)."""
    a, b = line[:-1], line[1:]
    ab = b - a
    L2 = np.maximum(np.sum(ab * ab, axis=1), 1e-12)
    t = np.clip(np.sum((p - a) * ab, axis=1) / L2, 0.0, 1.0)
    q = a + ab * t[:, None]
    d2 = np.sum((p - q) ** 2, axis=1)
    k = int(np.argmin(d2))
    hd = math.atan2(ab[k, 1], ab[k, 0])
    cross = ab[k, 0] * (p[1] - a[k, 1]) - ab[k, 1] * (p[0] - a[k, 0])
    off = math.copysign(math.sqrt(d2[k]), cross) if d2[k] > 0 else 0.0
    s = float(np.sum(np.sqrt(L2[:k]))) + float(t[k] * math.sqrt(L2[k]))
    return off, hd, s


# ---------------------------------------------------------------------------------------------
# The subject's lane over time
# ---------------------------------------------------------------------------------------------
def assign_lanelets(road: Road, positions: np.ndarray, yaws: np.ndarray | None = None) -> list[int | None]:
    """Lanelet per step: one that contains the centre and runs the vehicle's way (within 0.6 rad),
    kept while it still does, so a vehicle on a boundary does not flicker; among overlapping
    lanelets (intersections) the one nearest in offset and heading."""
    cands = road.net.find_lanelet_by_position([np.asarray(p) for p in positions])
    out: list[int | None] = []
    prev = None

    def fit(x, k):
        off, hd, _ = project(road.centre[x], positions[k])
        dh = abs(float(wrap(yaws[k] - hd))) if yaws is not None else 0.0
        return off, dh

    for k, c in enumerate(cands):
        c = [x for x in c if x in road.ll]
        if yaws is not None and len(c) > 1:
            along = [x for x in c if fit(x, k)[1] < 0.6]
            c = along or c
        if prev is not None and prev in c:
            cur = prev
        elif not c:
            cur = prev
        else:
            succ = [x for x in c if prev is not None and road.relation(prev, x) in ("same", "succ")]
            pool = succ or c
            if len(pool) > 1:
                cur = min(pool, key=lambda x: (abs(fit(x, k)[0]) + 5.0 * fit(x, k)[1], x))
            else:
                cur = pool[0]
        out.append(cur)
        prev = cur
    # leading None (vehicle starts off the map): take the first known lanelet
    first = next((x for x in out if x is not None), None)
    return [first if x is None else x for x in out]


def filter_lane_changes(road: Road, lanelets: list[int | None], dt: float, positions=None):
    """Apply the 1 s dwell rule. Returns (lanelet per step after filtering, list of changes
    {step, dir, from_lane, to_lane}). During an excursion shorter than the dwell the lane stays the
    old one (its lanelet nearest to the vehicle)."""
    n = len(lanelets)
    dwell = int(round(DWELL_S / dt))
    lanes = [road.lane[x] if x is not None else None for x in lanelets]
    out = list(lanelets)
    changes = []
    cur_ll = lanelets[0]
    for k in range(1, n):
        if lanelets[k] is None or cur_ll is None:
            cur_ll = lanelets[k] if cur_ll is None else cur_ll
            out[k] = cur_ll
            continue
        if lanes[k] == road.lane[cur_ll]:
            cur_ll = lanelets[k]
            out[k] = cur_ll
            continue
        rel = road.relation(cur_ll, lanelets[k])
        if rel == "succ":
            cur_ll = lanelets[k]
            out[k] = cur_ll
            continue
        stays = k + dwell - 1 < n and all(lanes[j] == lanes[k] for j in range(k, k + dwell))
        if stays:
            if rel in ("left", "right"):
                changes.append({"step": k, "dir": rel, "from_lane": road.lane[cur_ll], "to_lane": lanes[k]})
            cur_ll = lanelets[k]
        elif positions is not None:
            # still on the old lane: its lanelet (this one or a successor) nearest to the vehicle
            opts = [cur_ll] + road.succ[cur_ll]
            cur_ll = min(opts, key=lambda x: (abs(project(road.centre[x], positions[k])[0]), x))
        out[k] = cur_ll
    return out, changes


# ---------------------------------------------------------------------------------------------
# Messages
# ---------------------------------------------------------------------------------------------
@dataclass
class Options:
    ahead: float = 120.0
    behind: float = 40.0
    max_objects: int = cl.MAX_OBJECTS
    object_range: float = 150.0
    speed_limit: float | None = None
    pos_std: float = 0.1


def fit_lane(line_xy: np.ndarray, real_start: bool, real_end: bool, ex, ey, yaw, opt: Options):
    """Cubic fit of a centre line in the ego frame. Returns (c[4], x_start, x_end) or None."""
    c, s = math.cos(yaw), math.sin(yaw)
    rel = line_xy - np.array([ex, ey])
    x = rel[:, 0] * c + rel[:, 1] * s
    y = -rel[:, 0] * s + rel[:, 1] * c
    if len(x) < 2:
        return None
    # keep the part that runs forward (y(x) must be a function): stop where it turns > 60 deg
    dx, dy = np.diff(x), np.diff(y)
    ang = np.arctan2(dy, dx)
    bad = np.where((np.abs(ang) > math.radians(60)) | (dx <= 0))[0]
    # split at the bad segment nearest to the ego and keep the piece containing x ~ 0
    k0 = int(np.argmin(np.abs(x)))
    lo, hi = 0, len(x) - 1
    for b in bad:
        if b < k0:
            lo = b + 1
        elif b >= k0:
            hi = b
            real_end = True
            break
    if hi - lo < 1:
        return None
    x, y = x[lo:hi + 1], y[lo:hi + 1]
    if lo > 0:
        real_start = True
    # extend straight where the map ends (not a lane end)
    if not real_end and x[-1] < opt.ahead:
        h = math.atan2(y[-1] - y[-2], x[-1] - x[-2])
        ext = np.linspace(x[-1], opt.ahead + 10, 8)[1:]
        x = np.concatenate([x, ext])
        y = np.concatenate([y, y[-1] + (ext - x[-len(ext) - 1]) * math.tan(h)])
    if not real_start and x[0] > -opt.behind:
        h = math.atan2(y[1] - y[0], x[1] - x[0])
        ext = np.linspace(-opt.behind - 10, x[0], 8)[:-1]
        y = np.concatenate([y[0] + (ext - x[0]) * math.tan(h), y])
        x = np.concatenate([ext, x])
    m = (x >= -opt.behind) & (x <= opt.ahead)
    if np.count_nonzero(m) < 2:
        return None
    xs, ys = x[m], y[m]
    # resample uniformly so dense vertex clusters do not dominate the fit
    xu = np.linspace(xs[0], xs[-1], max(8, int((xs[-1] - xs[0]) / 2.0)))
    yu = np.interp(xu, xs, ys)
    deg = 3 if len(xu) >= 4 else 1
    vander = np.vander(xu, deg + 1, increasing=True)
    coef = np.linalg.lstsq(vander, yu, rcond=None)[0]
    cc = [float(v) for v in coef] + [0.0] * (4 - len(coef))
    x_start = float(xs[0]) if real_start else float(min(xs[0], -opt.behind))
    x_end = float(xs[-1]) if real_end else max(float(xs[-1]), opt.ahead)
    return cc, x_start, x_end


class Converter:
    def __init__(self, scenario_path: str | None, opt: Options | None = None, scenario=None, name: str = ""):
        """Read the CommonRoad file at scenario_path (or take an already loaded `scenario`)."""
        self.path = str(scenario_path) if scenario_path else ""
        self.name = Path(scenario_path).stem if scenario_path else (name or "scenario")
        self.opt = opt or Options()
        if scenario is None:
            from commonroad.common.file_reader import CommonRoadFileReader
            scenario, _ = CommonRoadFileReader(self.path).open()
        self.scenario = scenario
        self.dt = float(self.scenario.dt)
        net = self.scenario.lanelet_network
        has_signs = any(True for _ in net.traffic_signs)
        if self.opt.speed_limit is not None:
            default = self.opt.speed_limit
        elif has_signs or "peach" in self.name.lower():
            default = URBAN_LIMIT
        else:
            default = US101_LIMIT
        self.road = Road(net, default)
        dyn = [make_track(o, self.dt) for o in self.scenario.dynamic_obstacles]
        n_total = max([int(t.steps[-1]) + 1 for t in dyn] + [1])
        stat = [make_track(o, self.dt, n_total) for o in self.scenario.static_obstacles]
        self.tracks = {t.oid: t for t in dyn + stat}
        self.vehicle_ids = sorted(t.oid for t in dyn if len(t.steps) >= 2)

    def lanes_of(self, ego_id: int):
        tr = self.tracks[ego_id]
        raw = assign_lanelets(self.road, tr.pos, tr.yaw)
        return raw, filter_lane_changes(self.road, raw, self.dt, tr.pos)

    def convert(self, ego_id: int, out_path: str) -> dict:
        t = cl.load_types()
        opt, road = self.opt, self.road
        ego = self.tracks[ego_id]
        raw, (lanelets, changes) = self.lanes_of(ego_id)
        n = len(ego.steps)
        speed = np.asarray(ego.vel, dtype=float)
        accel = np.gradient(speed, self.dt) if n > 1 else np.zeros(n)
        yaw_u = np.unwrap(ego.yaw)
        yaw_rate = np.gradient(yaw_u, self.dt) if n > 1 else np.zeros(n)
        visited = set(x for x in lanelets if x is not None)
        # A lane change at step k shows as the rel-0 id becoming the id of the +1/-1 lane of step
        # k-1: at k-1 that lane is the one the ego moves into (maps split lanes at their lanelet
        # boundaries, so the neighbour found by adjacency can be another lanelet of that side).
        into = {c["step"] - 1: (c["dir"], lanelets[c["step"]]) for c in changes if c["step"] >= 1}
        others = [tr for tr in self.tracks.values() if tr.oid != ego_id]
        lane_ids_seen = []
        with cl.LogWriter(out_path) as log:
            for i in range(n):
                k = int(ego.steps[i])
                utime = UTIME_BASE + int(round(k * self.dt * 1e6))
                ex, ey = float(ego.pos[i, 0]), float(ego.pos[i, 1])
                yaw = float(ego.yaw[i])
                cy, sy = math.cos(yaw), math.sin(yaw)
                cur = lanelets[i]
                # --- road
                road_msg = t.road_msg_t()
                lanes = []
                if cur is not None:
                    chain = [(0, cur)]
                    used = {road.lane[cur]}
                    for side, step in (("left", 1), ("right", -1)):
                        j, r = cur, 0
                        while len(chain) < cl.MAX_LANES and abs(r) < 4:
                            if r == 0 and into.get(i, (None,))[0] == side:
                                j = into[i][1]   # the lanelet the ego moves into at the next step
                            else:
                                j = road.neighbour(j, side, ego.pos[i])
                            if j is None or road.lane[j] in used:
                                break
                            used.add(road.lane[j])
                            r += step
                            chain.append((r, j))
                    for rel, lid in chain:
                        line, rs, re_ = road.polyline(lid, opt.ahead + 20, opt.behind + 20,
                                                      visited if rel == 0 else frozenset())
                        fit = fit_lane(line, rs, re_, ex, ey, yaw, opt)
                        if fit is None:
                            if rel == 0:
                                fit = ([0.0, 0.0, 0.0, 0.0], -opt.behind, opt.ahead)
                            else:
                                continue
                        lanes.append((rel, lid, fit))
                ego_off, ego_hd = 0.0, 0.0
                if cur is not None:
                    line0, _, _ = road.polyline(cur, 30.0, 30.0, visited)
                    ego_off, lane_hd, _ = project(line0, ego.pos[i])
                    ego_hd = float(wrap(yaw - lane_hd))
                lanes.sort(key=lambda e: (abs(e[0]), -e[0]))
                road_msg.n_lane = len(lanes)
                for q, (rel, lid, (cc, xs, xe)) in enumerate(lanes):
                    lm = road_msg.lane[q]
                    lm.id = int(road.lane[lid])
                    lm.rel_index = int(rel)
                    lm.c = cc
                    lm.x_start_m, lm.x_end_m = xs, xe
                    lm.width_m = road.width_at(lid, ego.pos[i])
                    lm.mark_left, lm.mark_right = road.marks(lid)
                    lm.speed_limit_mps = float(road.limit[lid])
                    lm.type = road.lane_type(lid)
                    lm.restricted = road.restricted(lid)
                lane_ids_seen.append({int(rel): int(road.lane[lid]) for rel, lid, _ in lanes})
                # --- ego
                e = t.ego_msg_t()
                e.speed_mps = max(0.0, float(speed[i]))
                e.accel_mps2 = float(accel[i])
                e.yaw_rate_rps = float(yaw_rate[i])
                e.lat_offset_m = float(ego_off)
                e.heading_rad = float(ego_hd)
                e.length_m, e.width_m = ego.length, ego.width
                e.odom_x_m, e.odom_y_m, e.odom_yaw_rad = ex, ey, float(wrap(yaw))
                # --- objects
                objs = []
                for tr in others:
                    j = tr.index(k)
                    if j < 0:
                        continue
                    dx, dy = tr.pos[j, 0] - ex, tr.pos[j, 1] - ey
                    d = math.hypot(dx, dy)
                    if d > opt.object_range:
                        continue
                    objs.append((d, tr.oid, tr, j, dx, dy))
                objs.sort(key=lambda o: (o[0], o[1]))
                om = t.objects_msg_t()
                om.n_obj = min(len(objs), opt.max_objects)
                for q, (d, oid, tr, j, dx, dy) in enumerate(objs[:om.n_obj]):
                    o = om.obj[q]
                    o.id = int(oid)
                    o.cls = tr.cls
                    o.x_m = dx * cy + dy * sy
                    o.y_m = -dx * sy + dy * cy
                    rh = float(wrap(tr.yaw[j] - yaw))
                    o.heading_rad = rh
                    o.vx_mps = float(tr.vel[j]) * math.cos(rh)
                    o.vy_mps = float(tr.vel[j]) * math.sin(rh)
                    o.length_m, o.width_m = tr.length, tr.width
                    o.exist_prob = 1.0
                    o.pos_std_m = opt.pos_std
                # --- signals, route
                sig = self.signals(t, k, cur, lanes, ex, ey, yaw, visited)
                route = t.route_msg_t()
                route.valid = 0
                route.ap_lane_rel = 0
                route.dist_to_required_m = 0.0
                for ch, msg in ((cl.CH_EGO, e), (cl.CH_OBJECTS, om), (cl.CH_ROAD, road_msg),
                                (cl.CH_SIGNALS, sig), (cl.CH_ROUTE, route)):
                    log.write(ch, msg, utime)
        meta = {
            "scenario": self.name, "ego_id": int(ego_id), "steps": int(n), "dt_s": self.dt,
            "first_utime": UTIME_BASE + int(round(int(ego.steps[0]) * self.dt * 1e6)),
            "lane_changes": [{"t_s": round(c["step"] * self.dt, 3), "step": c["step"], "dir": c["dir"],
                              "from_lane": int(c["from_lane"]), "to_lane": int(c["to_lane"])}
                             for c in changes],
            "lane_changes_left": sum(1 for c in changes if c["dir"] == "left"),
            "lane_changes_right": sum(1 for c in changes if c["dir"] == "right"),
        }
        Path(str(out_path) + ".json").write_text(json.dumps(meta, indent=1) + "\n")
        return meta

    def signals(self, t, k, cur, lanes, ex, ey, yaw, visited):
        """Traffic lights on the lanes ahead, with their stop lines (none in the NGSIM 2018b files)."""
        sig = t.signals_msg_t()
        road = self.road
        lights = {tl.traffic_light_id: tl for tl in road.net.traffic_lights}
        if not lights or cur is None:
            return sig
        c, s = math.cos(yaw), math.sin(yaw)
        n = 0
        for rel, lid, _ in lanes:
            # this lanelet and its successors up to the lookahead
            j, dist, seen = lid, 0.0, set()
            while j is not None and j not in seen and n < cl.MAX_LIGHTS:
                seen.add(j)
                l = road.ll[j]
                for tid in sorted(l.traffic_lights or ()):
                    tl = lights.get(tid)
                    if tl is None or n >= cl.MAX_LIGHTS:
                        continue
                    try:
                        st = tl.get_state_at_time_step(k)
                    except Exception:  # noqa: BLE001 - no cycle: unknown
                        st = None
                    name = getattr(st, "name", "")
                    if name == "INACTIVE":
                        continue
                    state = {"RED": cl.LIGHT_RED, "RED_YELLOW": cl.LIGHT_AMBER, "YELLOW": cl.LIGHT_AMBER,
                             "GREEN": cl.LIGHT_GREEN}.get(name, cl.LIGHT_UNKNOWN)
                    if l.stop_line is not None and l.stop_line.start is not None:
                        p = (np.asarray(l.stop_line.start) + np.asarray(l.stop_line.end)) / 2
                    else:
                        p = road.centre[j][-1]
                    x = (p[0] - ex) * c + (p[1] - ey) * s
                    if x < -5.0 or x > self.opt.ahead:
                        continue
                    li = sig.light[n]
                    li.lane_id = int(road.lane[lid])
                    li.state = state
                    li.stop_line_x_m = float(x)
                    n += 1
                dist += float(np.sum(np.linalg.norm(np.diff(road.centre[j], axis=0), axis=1)))
                if dist > self.opt.ahead or not road.succ[j]:
                    break
                j = road._pick(road.succ[j], road.centre[j][-1] - road.centre[j][-2],
                               visited if rel == 0 else frozenset(), True)
        sig.n_light = n
        return sig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", help="CommonRoad XML file")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--ego-id", type=int, help="obstacle id of the recorded vehicle taken as the ego")
    g.add_argument("--all", action="store_true", help="one log per recorded vehicle")
    g.add_argument("--list", action="store_true", help="list the vehicles, their steps and lane changes")
    ap.add_argument("-o", "--out", help="output log (--ego-id) or folder (--all); default: out/convert/")
    ap.add_argument("--max-vehicles", type=int, default=0, help="with --all: only the first N vehicles")
    ap.add_argument("--speed-limit", type=float, help="speed limit in m/s where the map has no sign "
                    "(default: 65 mph without signs, 35 mph with signs or for Peachtree)")
    ap.add_argument("--lookahead", type=float, default=Options.ahead, help="lane fit range ahead, m")
    a = ap.parse_args(argv)
    if not os.path.isfile(a.scenario):
        print(f"commonroad2lcm: no such file: {a.scenario}", file=sys.stderr)
        return 2
    try:
        conv = Converter(a.scenario, Options(ahead=a.lookahead, speed_limit=a.speed_limit))
    except Exception as exc:  # noqa: BLE001 - a broken file gets one clear line
        print(f"commonroad2lcm: cannot read {a.scenario}: {exc}", file=sys.stderr)
        return 2
    if a.list:
        for vid in conv.vehicle_ids:
            _, (_, ch) = conv.lanes_of(vid)
            print(f"{vid}\tsteps={len(conv.tracks[vid].steps)}\tlane_changes=" +
                  ",".join(f"{c['dir']}@{c['step'] * conv.dt:.1f}s" for c in ch))
        return 0
    if a.ego_id is not None:
        if a.ego_id not in conv.tracks or a.ego_id not in conv.vehicle_ids:
            print(f"commonroad2lcm: no recorded vehicle {a.ego_id} in {a.scenario} "
                  f"(vehicles: {', '.join(map(str, conv.vehicle_ids[:20]))}...)", file=sys.stderr)
            return 2
        out = a.out or os.path.join("out", "convert", f"{conv.name}_{a.ego_id}.lcmlog")
        meta = conv.convert(a.ego_id, out)
        print(f"{out}: {meta['steps']} steps, lane changes left {meta['lane_changes_left']} "
              f"right {meta['lane_changes_right']}")
        return 0
    outdir = Path(a.out or os.path.join("out", "convert"))
    ids = conv.vehicle_ids[:a.max_vehicles] if a.max_vehicles > 0 else conv.vehicle_ids
    for vid in ids:
        out = outdir / f"{conv.name}_{vid}.lcmlog"
        meta = conv.convert(vid, str(out))
        print(f"{out}: {meta['steps']} steps, lane changes left {meta['lane_changes_left']} "
              f"right {meta['lane_changes_right']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
