#!/usr/bin/env python3
"""Replay every recorded vehicle of every CommonRoad scenario in a folder and aggregate the comparison.

  batch_replay.py FOLDER [-j N] [--max-vehicles N] [--out DIR] [--replay PATH] [--json FILE]
                  [--hold S] [-- extra cormp-replay options]

1. converts each scenario (FOLDER/*.xml) with tools/convert/commonroad2lcm.py, each recorded vehicle
   in turn as the ego (--max-vehicles N: the first N of each scenario), into DIR/logs/;
2. replays each log with cormp-replay into DIR/runs/<log>/ (summary.json and summary.txt kept;
   --keep-runs keeps the per-cycle files too: about 1 GB for the US-101 dev folder);
3. sums the replays' summary.json: per direction the driver's lane changes, how many each planner
   (cormp, MOBIL, SM1, utility) proposed within the window before the driver made them (share), the
   mean lead time (over the matched changes), the lane changes proposed that the driver never made,
   and the efficiency (average speed and acceleration, weighted by the replays' valid cycles); prints the
   table and writes it as JSON (DIR/aggregate.json unless --json).

Both stages run -j N processes at a time (default: the cores this process may use) and show their
progress. DIR defaults to out/batch/<folder name>.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools" / "convert"))

PLANNERS = ["cormp", "mobil", "sm1", "utility"]
EFF_ROWS = ["driver", "cormp", "mobil", "sm1", "utility"]
NAMES = {"cormp": "cormp", "mobil": "MOBIL", "sm1": "SM1", "utility": "utility", "driver": "driver"}


def default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def find_replay(explicit: str | None) -> Path | None:
    for cand in (explicit, os.environ.get("CORMP_REPLAY")):
        if cand:
            return Path(cand)
    build = Path(os.environ.get("CORMP_BUILD_DIR") or REPO / "build")
    p = build / "tools" / "replay" / "cormp-replay"
    if p.is_file():
        return p
    w = shutil.which("cormp-replay")
    return Path(w) if w else None


# ---------------------------------------------------------------------------------------------
# Aggregation (pure: tested on constructed summaries)
# ---------------------------------------------------------------------------------------------
def aggregate(summaries: list[dict]) -> dict:
    """Sum the agreement counts and weight the averages over replays' summary.json dicts."""
    agg = {"replays": len(summaries), "cycles": 0, "duration_s": 0.0,
           "driver": {"lane_changes_left": 0, "lane_changes_right": 0},
           "agreement": {}, "efficiency": {}}
    acc = {p: {d: {"driver": 0, "matched": 0, "lead_sum": 0.0} for d in ("left", "right")} for p in PLANNERS}
    pnm = {p: {"left": 0, "right": 0} for p in PLANNERS}
    eff = {r: {"w": 0, "speed": 0.0, "accel": 0.0} for r in EFF_ROWS}
    for s in summaries:
        cycles = int(s.get("cycles", 0))
        agg["cycles"] += cycles
        agg["duration_s"] += float(s.get("duration_s", 0.0))
        drv = s.get("driver", {})
        agg["driver"]["lane_changes_left"] += int(drv.get("lane_changes_left", 0))
        agg["driver"]["lane_changes_right"] += int(drv.get("lane_changes_right", 0))
        for p in PLANNERS:
            a = s.get("agreement", {}).get(p)
            if a is None:
                continue
            for d in ("left", "right"):
                x = a.get(d, {})
                m = int(x.get("matched", 0))
                acc[p][d]["driver"] += int(x.get("driver", 0))
                acc[p][d]["matched"] += m
                acc[p][d]["lead_sum"] += float(x.get("mean_lead_s", 0.0)) * m
            for d in ("left", "right"):
                pnm[p][d] += int(a.get("proposed_not_made", {}).get(d, 0))
        w = int(s.get("valid_cycles", cycles))  # the replay averages over its valid cycles
        for r in EFF_ROWS:
            e = s.get("efficiency", {}).get(r)
            if e is None or w <= 0:
                continue
            eff[r]["w"] += w
            eff[r]["speed"] += float(e.get("avg_speed_mps", 0.0)) * w
            eff[r]["accel"] += float(e.get("avg_accel_mps2", 0.0)) * w
    for p in PLANNERS:
        out = {}
        for d in ("left", "right"):
            x = acc[p][d]
            out[d] = {"driver": x["driver"], "matched": x["matched"],
                      "share": round(x["matched"] / x["driver"], 4) if x["driver"] else None,
                      "mean_lead_s": round(x["lead_sum"] / x["matched"], 4) if x["matched"] else None}
        tot_d = acc[p]["left"]["driver"] + acc[p]["right"]["driver"]
        tot_m = acc[p]["left"]["matched"] + acc[p]["right"]["matched"]
        out["all"] = {"driver": tot_d, "matched": tot_m, "share": round(tot_m / tot_d, 4) if tot_d else None}
        out["proposed_not_made"] = dict(pnm[p])
        agg["agreement"][p] = out
    for r in EFF_ROWS:
        w = eff[r]["w"]
        agg["efficiency"][r] = {"avg_speed_mps": round(eff[r]["speed"] / w, 4) if w else None,
                                "avg_accel_mps2": round(eff[r]["accel"] / w, 4) if w else None}
    agg["duration_s"] = round(agg["duration_s"], 3)
    return agg


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def format_table(agg: dict) -> str:
    lines = []
    d = agg["driver"]
    lines.append(f"replays: {agg['replays']}, cycles: {agg['cycles']}, replayed time: {agg['duration_s']:.1f} s, "
                 f"driver lane changes: {d['lane_changes_left']} left, {d['lane_changes_right']} right")
    lines.append("")
    lines.append("| planner | left matched | left share | left lead [s] | right matched | right share | "
                 "right lead [s] | proposed, not made (L/R) |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for p in PLANNERS:
        a = agg["agreement"][p]
        lines.append(f"| {NAMES[p]} | {a['left']['matched']}/{a['left']['driver']} | {_f(a['left']['share'], '.1%')} | "
                     f"{_f(a['left']['mean_lead_s'], '.2f')} | {a['right']['matched']}/{a['right']['driver']} | "
                     f"{_f(a['right']['share'], '.1%')} | {_f(a['right']['mean_lead_s'], '.2f')} | "
                     f"{a['proposed_not_made']['left']}/{a['proposed_not_made']['right']} |")
    lines.append("")
    lines.append("| | avg speed [m/s] | avg accel [m/s^2] |")
    lines.append("|---|---|---|")
    for r in EFF_ROWS:
        e = agg["efficiency"][r]
        lines.append(f"| {NAMES[r]} | {_f(e['avg_speed_mps'], '.2f')} | {_f(e['avg_accel_mps2'], '.3f')} |")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Stages
# ---------------------------------------------------------------------------------------------
def _convert_scenario(args):
    path, logdir, max_vehicles = args
    import commonroad2lcm as c2l
    conv = c2l.Converter(path)
    ids = conv.vehicle_ids[:max_vehicles] if max_vehicles > 0 else conv.vehicle_ids
    out = []
    for vid in ids:
        log = Path(logdir) / f"{conv.name}_{vid}.lcmlog"
        meta = conv.convert(vid, str(log))
        out.append((str(log), meta["lane_changes_left"], meta["lane_changes_right"]))
    return path, out


BULKY = ("out.lcmlog", "cycles.csv", "cycles.jsonl")


def _replay(replay: Path, log: str, rundir: Path, extra: list[str], keep: bool = False):
    rundir.mkdir(parents=True, exist_ok=True)
    cmd = [str(replay), "--quiet", "--out", str(rundir)] + extra + [log]
    p = subprocess.run(cmd, capture_output=True, text=True)
    summ = rundir / "summary.json"
    if p.returncode != 0 or not summ.is_file():
        return log, None, (p.stderr.strip() or f"exit {p.returncode}")
    if not keep:  # the per-cycle outputs of 1000+ replays take about 1 GB: keep the summaries only
        for name in BULKY:
            (rundir / name).unlink(missing_ok=True)
    try:
        return log, json.loads(summ.read_text()), None
    except json.JSONDecodeError as exc:
        return log, None, f"summary.json: {exc}"


class Progress:
    def __init__(self, what: str, total: int):
        self.what, self.total, self.done, self.t0 = what, total, 0, time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last = -1.0

    def tick(self, note: str = ""):
        self.done += 1
        now = time.monotonic()
        el = now - self.t0
        if not self.tty and self.done != self.total and now - self.last < 2.0:
            return
        self.last = now
        eta = el / self.done * (self.total - self.done) if self.done else 0.0
        msg = f"{self.what}: {self.done}/{self.total} ({100.0 * self.done / max(1, self.total):.0f}%), " \
              f"{el:.0f} s, about {eta:.0f} s left {note}"
        if self.tty:
            sys.stderr.write("\r" + msg[:150].ljust(150))
            if self.done == self.total:
                sys.stderr.write("\n")
        else:
            sys.stderr.write(msg + "\n")
        sys.stderr.flush()


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", help="folder of CommonRoad scenario files (*.xml), or a folder name in "
                    "$CORMP_DATA_DIR (default ../shared/data beside the repository)")
    ap.add_argument("-j", "--jobs", type=int, default=default_jobs(), help="processes at a time (default: cores)")
    ap.add_argument("--max-vehicles", type=int, default=0, help="convert only the first N vehicles per scenario")
    ap.add_argument("--out", help="work folder (default out/batch/<folder name>)")
    ap.add_argument("--replay", help="cormp-replay binary (default $CORMP_REPLAY, <build>/tools/replay/cormp-replay)")
    ap.add_argument("--json", help="aggregate JSON file (default <out>/aggregate.json)")
    ap.add_argument("--skip-convert", action="store_true", help="reuse the logs already in <out>/logs")
    ap.add_argument("--keep-runs", action="store_true",
                    help="keep every replay's out.lcmlog and cycles files (default: summaries only)")
    ap.add_argument("--hold", default="0.9",
                    help="cormp-replay --hold: a driver lane change counts once the new lane is kept this "
                         "long (default 0.9 s: 10 samples at 0.1 s, the definition the NGSIM data's counts use)")
    a = ap.parse_args(argv)
    folder = Path(a.folder)
    if not folder.is_dir():  # a bare name: look in $CORMP_DATA_DIR (default ../shared/data beside the repo)
        data = Path(os.environ.get("CORMP_DATA_DIR") or REPO.parent / "shared" / "data")
        if (data / a.folder).is_dir():
            folder = data / a.folder
    scenarios = sorted(folder.glob("*.xml"))
    if not scenarios:
        print(f"batch_replay: no *.xml scenarios in {folder}", file=sys.stderr)
        return 2
    if a.jobs < 1:
        ap.error("-j must be >= 1")
    if a.hold and "--hold" not in extra:
        extra = ["--hold", a.hold] + extra
    replay = find_replay(a.replay)
    if replay is None or not replay.is_file():
        print("batch_replay: cormp-replay not found (build it: cmake --build build, or pass --replay)",
              file=sys.stderr)
        return 2
    out = Path(a.out or REPO / "out" / "batch" / folder.name)
    logdir, rundir = out / "logs", out / "runs"
    t_start = time.monotonic()
    # 1. convert
    logs: list[tuple[str, int, int]] = []
    if a.skip_convert:
        for lg in sorted(logdir.glob("*.lcmlog")):
            meta = json.loads(Path(str(lg) + ".json").read_text())
            logs.append((str(lg), meta["lane_changes_left"], meta["lane_changes_right"]))
    else:
        if logdir.exists():
            shutil.rmtree(logdir)
        logdir.mkdir(parents=True)
        prog = Progress("convert", len(scenarios))
        with ProcessPoolExecutor(max_workers=a.jobs) as ex:
            futs = [ex.submit(_convert_scenario, (str(s), str(logdir), a.max_vehicles)) for s in scenarios]
            for f in as_completed(futs):
                path, got = f.result()
                logs.extend(got)
                prog.tick(Path(path).name)
        logs.sort()
    t_conv = time.monotonic() - t_start
    conv_left = sum(x[1] for x in logs)
    conv_right = sum(x[2] for x in logs)
    # 2. replay
    if rundir.exists():
        shutil.rmtree(rundir)
    summaries, failures = [], []
    prog = Progress("replay", len(logs))
    with ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = [ex.submit(_replay, replay, lg, rundir / Path(lg).stem, extra, a.keep_runs) for lg, _, _ in logs]
        for f in as_completed(futs):
            log, summ, err = f.result()
            if summ is None:
                failures.append({"log": log, "error": err})
            else:
                summaries.append(summ)
            prog.tick()
    summaries.sort(key=lambda s: s.get("log", ""))
    t_total = time.monotonic() - t_start
    agg = aggregate(summaries)
    agg["folder"] = folder.name
    agg["scenarios"] = len(scenarios)
    agg["converter_lane_changes"] = {"left": conv_left, "right": conv_right}
    agg["failures"] = failures
    agg["jobs"] = a.jobs
    agg["seconds"] = {"convert": round(t_conv, 1), "total": round(t_total, 1)}
    print(f"batch_replay: {folder.name}: {len(scenarios)} scenarios, {len(logs)} vehicles, "
          f"{len(failures)} failed replays; converter lane changes {conv_left} left, {conv_right} right")
    print(format_table(agg))
    print(f"time: {t_total:.1f} s with -j {a.jobs} (conversion {t_conv:.1f} s)")
    for fl in failures[:10]:
        print(f"failed: {fl['log']}: {fl['error']}", file=sys.stderr)
    js = Path(a.json) if a.json else out / "aggregate.json"
    js.parent.mkdir(parents=True, exist_ok=True)
    js.write_text(json.dumps(agg, indent=1) + "\n")
    print(f"wrote {js}")
    return 1 if failures and not summaries else 0


if __name__ == "__main__":
    sys.exit(main())
