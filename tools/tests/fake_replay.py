#!/usr/bin/env python3
"""A stand-in for cormp-replay in the tools' tests: reads a log and writes summary.json and
cycles.jsonl in the agreed formats, with the driver's lane changes detected as cormp-replay defines
them (the rel-0 lane id becomes the id the +1 lane (left) or -1 lane (right) had one step before)
and every planner agreeing with nothing. Usage: fake_replay.py [--quiet] --out DIR LOG"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "convert"))
import cormp_lcm as cl  # noqa: E402


def lane_changes(path):
    left = right = 0
    prev = None
    speeds = []
    for _, ch, m in cl.read_log(path):
        if ch == cl.CH_EGO:
            speeds.append(m.speed_mps)
        if ch != cl.CH_ROAD:
            continue
        ids = {int(l.rel_index): int(l.id) for l in m.lane[:m.n_lane]}
        if prev is not None and ids.get(0) != prev.get(0):
            if ids.get(0) == prev.get(1):
                left += 1
            elif ids.get(0) == prev.get(-1):
                right += 1
        prev = ids
    return left, right, speeds


def main(argv):
    out = Path(argv[argv.index("--out") + 1])
    log = argv[-1]
    left, right, speeds = lane_changes(log)
    out.mkdir(parents=True, exist_ok=True)
    none = {"driver": 0, "matched": 0, "share": 0.0, "mean_lead_s": 0.0}
    summ = {"log": log, "events": {"read": 0, "used": 0, "rejected": 0, "rejected_by_reason": {}, "other_channels": 0,
                                   "truncated": 0, "garbage_bytes": 0, "backwards_utime": 0},
            "cycles": len(speeds), "duration_s": round(0.1 * max(0, len(speeds) - 1), 4),
            "driver": {"lane_changes_left": left, "lane_changes_right": right},
            "agreement": {p: {"left": dict(none, driver=left), "right": dict(none, driver=right),
                              "proposed_not_made": {"left": 0, "right": 0}} for p in ("cormp", "mobil", "sm1", "utility")},
            "efficiency": {p: {"avg_speed_mps": round(sum(speeds) / max(1, len(speeds)), 4), "avg_accel_mps2": 0.0}
                           for p in ("driver", "cormp", "mobil", "sm1", "utility")}}
    (out / "summary.json").write_text(json.dumps(summ, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
