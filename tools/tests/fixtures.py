"""Hand-made replay outputs in the formats cormp-replay writes (cycles.jsonl, summary.json)."""
from __future__ import annotations

import json
import math
from pathlib import Path

MANEUVERS = ["CLL", "CLR", "KLA", "KLS", "KLD", "STOP"]
STATES = ["acquired", "desired", "threatened", "loss"]


def _state(mu: float) -> str:
    return STATES[0] if mu >= 0.75 else STATES[1] if mu >= 0.5 else STATES[2] if mu >= 0.25 else STATES[3]


def make_cycles(n: int = 200, dt: float = 0.1) -> list[dict]:
    """A drive in which the driver changes left at 8 s and right at 15 s; cormp proposes each 2 s
    earlier, MOBIL proposes left only, SM1 never, utility proposes an extra right at 3 s."""
    rows = []
    lane = 101
    for k in range(n):
        t = k * dt
        if abs(t - 8.0) < 1e-9:
            lane = 102
        if abs(t - 15.0) < 1e-9:
            lane = 101
        drv = "CLL" if 7.0 <= t < 8.0 else "CLR" if 14.0 <= t < 15.0 else "NLC"
        dec = "CLL" if 6.0 <= t < 8.0 else "CLR" if 13.0 <= t < 15.0 else "KLS"
        mob = "CLL" if 7.0 <= t < 8.0 else "NLC"
        uti = "CLR" if 3.0 <= t < 3.5 else "NLC"
        mans = {}
        for i, m in enumerate(MANEUVERS):
            feas = not (m == "CLR" and lane == 101 and not 13.0 <= t < 15.0) and m != "STOP"
            mu = [round(0.5 + 0.4 * math.sin(0.1 * k + i + j), 4) for j in range(6)]
            mans[m] = {"feasible": feas, "reject": "none" if feas else "road_edge", "mu": mu,
                       "state": [_state(x) for x in mu], "V": round(sum(mu) / 6, 4)}
        rows.append({"t_s": round(t, 4), "utime": 1_000_000 + k * 100_000, "cycle": k, "decision": dec,
                     "fallback": 0, "lat_mode": 0, "target_speed_mps": 25.0, "accel_cmd_mps2": 0.0,
                     "margin": 0.05, "ego_speed_mps": 24.0 + 0.01 * k, "ego_accel_mps2": 0.1,
                     "ego_lane_id": lane, "driver_lat": drv, "driver_lon": "HOLD",
                     "baselines": {"mobil": mob, "sm1": "NLC", "utility": uti},
                     "baseline_speed": {"mobil": 26.0, "sm1": 24.5, "utility": 25.5},
                     "maneuvers": mans})
    return rows


def write_cycles(folder: Path, rows: list[dict]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / "cycles.jsonl"
    with open(p, "w", encoding="utf-8") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    return p


def make_summary(log: str, cycles: int, duration: float, left: int, right: int,
                 agreement: dict, efficiency: dict) -> dict:
    """agreement: planner -> {"left": (matched, [lead times]), "right": (...), "pnm": (l, r)}."""
    agr = {}
    for p, a in agreement.items():
        d = {}
        for side, n_drv in (("left", left), ("right", right)):
            matched, leads = a[side]
            d[side] = {"driver": n_drv, "matched": matched, "share": round(matched / n_drv, 4) if n_drv else 0.0,
                       "mean_lead_s": round(sum(leads) / len(leads), 4) if leads else 0.0}
        d["proposed_not_made"] = {"left": a["pnm"][0], "right": a["pnm"][1]}
        agr[p] = d
    return {"log": log, "events": {"read": cycles * 5, "used": cycles * 5, "rejected": 0,
                                   "rejected_by_reason": {}, "other_channels": 0, "truncated": 0,
                                   "garbage_bytes": 0, "backwards_utime": 0},
            "cycles": cycles, "duration_s": duration,
            "driver": {"lane_changes_left": left, "lane_changes_right": right},
            "agreement": agr,
            "efficiency": {p: {"avg_speed_mps": v[0], "avg_accel_mps2": v[1]} for p, v in efficiency.items()}}
