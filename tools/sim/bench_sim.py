#!/usr/bin/env python3
"""Closed-loop benchmark: cormp beside each simulator's own driver, same seeds.

  bench_sim.py --episodes 100 --sim highway --env highway-v0
  bench_sim.py --episodes 50 --sim sumo --sumo urban
  bench_sim.py --episodes 5 --sim all          # every environment and scenario

Prints one table per simulator and environment (cormp | baseline) and writes
every episode's figures as JSON with --json. Seeds are seed0 .. seed0+N-1.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

HW_ENVS = ["highway-v0", "merge-v0", "exit-v0"]
SUMO_KINDS = ["urban", "highway"]

_PLANNER = None


def _planner(args_d: dict, rate_hz: float):
    global _PLANNER
    import cormp_bridge as cb
    if _PLANNER is None or _PLANNER.rate_hz != rate_hz:
        _PLANNER = cb.Planner(args_d["build"], profile=args_d["profile"], rate_hz=rate_hz)
    return _PLANNER


def _job(job):
    sim, env, seed, driver, args_d = job
    t0 = time.time()
    if sim == "highway":
        import sim_highway as sh
        pl = _planner(args_d, float(args_d["policy_hz"])) if driver == "cormp" else None
        m = sh.run_episode(env, seed, driver, pl, policy_hz=args_d["policy_hz"],
                           longitudinal=args_d["longitudinal"])
    else:
        import sim_sumo as ss
        pl = _planner(args_d, 1.0 / ss.STEP_S) if driver == "cormp" else None
        m = ss.run(env, seed, driver, pl, max_ego_s=args_d["sumo_max_s"])
    m["wall_s"] = time.time() - t0
    return m


def _hw_table(rows: list[dict], env: str) -> str:
    def agg(d):
        rs = [r for r in rows if r["driver"] == d]
        n = len(rs)
        steps = sum(r["steps"] for r in rs) or 1
        km = sum(r["dist_m"] for r in rs) / 1000.0 or 1e-9
        return {
            "episodes": f"{n}",
            "completed": f"{sum(r['completed'] for r in rs)}",
            "collisions (rate)": f"{sum(r['collision'] for r in rs)} ({sum(r['collision'] for r in rs) / max(n, 1):.2f})",
            "mean speed [m/s]": f"{sum(r['speed_sum'] for r in rs) / steps:.2f}",
            "distance [km]": f"{km:.1f}",
            "lane changes / km": f"{sum(r['lane_changes'] for r in rs) / km:.2f}",
            "hard brakes (< -4 m/s^2)": f"{sum(r['hard_brakes'] for r in rs)}",
            "flip-flops (within 4 s)": f"{sum(r['flip_flops'] for r in rs)}",
            "time with TTC < 2 s [%]": f"{100.0 * sum(r['ttc_low_steps'] for r in rs) / steps:.2f}",
            "exits taken": f"{sum(r['exit'] for r in rs)}/{n}" if env == "exit-v0" else "-",
            "fallback decisions": f"{sum(r['fallbacks'] for r in rs)}" if d == "cormp" else "-",
            "rejected inputs": f"{sum(r['rejected_inputs'] for r in rs)}" if d == "cormp" else "-",
        }
    return _table(f"highway-env {env}", agg("cormp"), agg("idm"), "IDM+MOBIL")


def _sumo_table(rows: list[dict], kind: str) -> str:
    def agg(d):
        rs = [r for r in rows if r["driver"] == d]
        n = len(rs)
        steps = sum(r["steps"] for r in rs) or 1
        return {
            "runs": f"{n}",
            "ego arrived": f"{sum(r['arrived'] for r in rs)}",
            "collisions": f"{sum(r['collision'] for r in rs)}",
            "red-light violations": f"{sum(r['red_light'] for r in rs)}",
            "entered crossing with pedestrian": f"{sum(r['crosswalk'] for r in rs)}",
            "speed-limit violations": f"{sum(r['speeding'] for r in rs)}",
            "time over the limit [%]": f"{100.0 * sum(r['speeding_steps'] for r in rs) / steps:.2f}",
            "mean speed [m/s]": f"{sum(r['speed_sum'] for r in rs) / steps:.2f}",
            "stops (per run)": f"{sum(r['stops'] for r in rs)} ({sum(r['stops'] for r in rs) / max(n, 1):.1f})",
            "stops at a red light": f"{sum(r['stopped_at_red'] for r in rs)}",
            "lane changes": f"{sum(r['lane_changes'] for r in rs)}",
            "fallback decisions": f"{sum(r['fallbacks'] for r in rs)}" if d == "cormp" else "-",
            "rejected inputs": f"{sum(r['rejected_inputs'] for r in rs)}" if d == "cormp" else "-",
        }
    return _table(f"SUMO {kind}", agg("cormp"), agg("sumo"), "SUMO default")


def _table(title: str, a: dict, b: dict, bname: str) -> str:
    w = max(len(k) for k in a) + 2
    lines = [f"== {title} ==", f"{'metric':<{w}}{'cormp':>14}{bname:>16}"]
    for k in a:
        lines.append(f"{k:<{w}}{a[k]:>14}{b[k]:>16}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", "-n", type=int, default=10, help="seeds per environment (default 10)")
    ap.add_argument("--sim", choices=["highway", "sumo", "all"], default="all")
    ap.add_argument("--env", default=None, help=f"highway-env environments, comma separated ({','.join(HW_ENVS)}, "
                                                 "highway-fast-v0); default highway-v0 (all three with --sim all)")
    ap.add_argument("--sumo", default=None, help="SUMO scenarios, comma separated (urban,highway); default urban "
                                                  "(both with --sim all)")
    ap.add_argument("--seed0", type=int, default=0)
    ap.add_argument("--jobs", "-j", type=int, default=2)
    ap.add_argument("--policy-hz", type=int, default=5, help="highway-env decision rate (default 5 Hz)")
    ap.add_argument("--longitudinal", choices=["accel", "discrete"], default="accel",
                    help="highway-env: cormp's acceleration command as the speed setpoint (default), or "
                         "FASTER/IDLE/SLOWER alone")
    ap.add_argument("--sumo-max-s", type=float, default=240.0, help="longest ego drive in SUMO (default 240 s)")
    ap.add_argument("--profile", default="regular", choices=["regular", "aggressive", "fuel-efficient"])
    ap.add_argument("--build", default=None, help="build folder (default $CORMP_BUILD_DIR or <repo>/build)")
    ap.add_argument("--json", type=Path, default=None, help="write every episode's figures here")
    a = ap.parse_args(argv)

    envs = a.env.split(",") if a.env else (HW_ENVS if a.sim == "all" else ["highway-v0"])
    kinds = a.sumo.split(",") if a.sumo else (SUMO_KINDS if a.sim == "all" else ["urban"])
    args_d = {"build": a.build, "profile": a.profile, "policy_hz": a.policy_hz, "longitudinal": a.longitudinal, "sumo_max_s": a.sumo_max_s}
    jobs = []
    for s in range(a.seed0, a.seed0 + a.episodes):
        if a.sim in ("highway", "all"):
            for e in envs:
                jobs += [("highway", e, s, "cormp", args_d), ("highway", e, s, "idm", args_d)]
        if a.sim in ("sumo", "all"):
            for k in kinds:
                jobs += [("sumo", k, s, "cormp", args_d), ("sumo", k, s, "sumo", args_d)]
    t0 = time.time()
    if a.jobs > 1:
        with mp.get_context("spawn").Pool(a.jobs) as pool:
            rows = pool.map(_job, jobs, chunksize=1)
    else:
        rows = [_job(j) for j in jobs]
    wall = time.time() - t0
    out = []
    for e in envs if a.sim in ("highway", "all") else []:
        out.append(_hw_table([r for r in rows if r.get("env") == e], e))
    for k in kinds if a.sim in ("sumo", "all") else []:
        out.append(_sumo_table([r for r in rows if r.get("kind") == k], k))
    print("\n\n".join(out))
    print(f"\n{len(jobs)} runs, seeds {a.seed0}..{a.seed0 + a.episodes - 1}, {wall:.0f} s wall with {a.jobs} jobs")
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
