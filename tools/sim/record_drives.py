#!/usr/bin/env python3
"""Record closed-loop drives as LCM event logs of the project's types, with the
simulator's own driver at the wheel (highway-env's IDM+MOBIL ego, SUMO's
default driver): the perception inputs on the standard channels (CORMP_EGO,
CORMP_OBJECTS, CORMP_ROAD, CORMP_SIGNALS, CORMP_ROUTE), replayable with
cormp-replay, which detects the recorded driver's lane and speed changes.

  record_drives.py --out logs            # logs/highway-env.lcmlog, logs/sumo-urban.lcmlog

Every message of one instant carries the same utime. The objects message has
a fixed capacity of 64 (about 5 kB whatever the count), so the drives are
short and recorded at 5 Hz to keep the files small.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


class LogWriter:
    """LCM event log through the lcm Python module; optional decimation by utime."""

    def __init__(self, path: Path, period_us: int = 0, t0_us: int = 0):
        import lcm
        path.parent.mkdir(parents=True, exist_ok=True)
        self.log = lcm.EventLog(str(path), "w", overwrite=True)
        self.period_us, self.t0_us = period_us, t0_us
        self.events = 0
        self.utimes = set()

    def __call__(self, channel: str, utime: int, data: bytes) -> None:
        if self.period_us and (utime - self.t0_us) % self.period_us != 0:
            return
        self.log.write_event(utime, channel, data)
        self.events += 1
        self.utimes.add(utime)

    def close(self) -> None:
        self.log.close()


def record_highway(path: Path, env: str, seed: int, duration: float) -> dict:
    import sim_highway as sh
    w = LogWriter(path)
    m = sh.run_episode(env, seed, "idm", None, policy_hz=5, duration=duration, recorder=w)
    w.close()
    return {"file": str(path), "events": w.events, "instants": len(w.utimes), "bytes": path.stat().st_size,
            "lane_changes": m["lane_changes"], "collision": m["collision"], "time_s": m["time_s"]}


def record_sumo(path: Path, kind: str, seed: int, duration: float) -> dict:
    import sim_sumo as ss
    w = LogWriter(path, period_us=200_000, t0_us=ss.EPOCH_US)
    m = ss.run(kind, seed, "sumo", None, max_ego_s=duration, recorder=w)
    w.close()
    return {"file": str(path), "events": w.events, "instants": len(w.utimes), "bytes": path.stat().st_size,
            "stops": m["stops"], "stopped_at_red": m["stopped_at_red"], "collision": m["collision"],
            "time_s": m["time_s"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("logs"))
    ap.add_argument("--highway-env", default="highway-v0")
    ap.add_argument("--highway-seed", type=int, default=2)
    ap.add_argument("--highway-s", type=float, default=14.0, help="length of the highway-env drive (s)")
    ap.add_argument("--sumo-seed", type=int, default=3)
    ap.add_argument("--sumo-s", type=float, default=24.0, help="length of the SUMO urban drive (s)")
    ap.add_argument("--build", default=None)
    a = ap.parse_args(argv)
    if a.build:
        import os
        os.environ["CORMP_BUILD_DIR"] = a.build
    r1 = record_highway(a.out / "highway-env.lcmlog", a.highway_env, a.highway_seed, a.highway_s)
    print("highway-env:", r1)
    r2 = record_sumo(a.out / "sumo-urban.lcmlog", "urban", a.sumo_seed, a.sumo_s)
    print("sumo-urban:", r2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
