#!/usr/bin/env python3
"""Pictures of one cormp-replay run, from its cycles.jsonl.

  plot_replay.py DIR [--format png|svg] [--title TEXT]

Reads DIR/cycles.jsonl (written by `cormp-replay --out DIR`) and writes into DIR:
  lateral.png    the lateral decisions over time as stacked rows: driver, cormp, MOBIL, SM1, utility
                 (change left / change right / keep lane), like the paper's figure
  resources.png  mu of each resource (safety, comfort, objective, a-priori lane, energy,
                 crowdedness) per maneuver over time, one subplot per resource
  profit.png     the profit V of each feasible maneuver over time, the chosen one marked
  speed.png      the recorded speed against cormp's and the baselines' target speeds
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

MANEUVERS = ["CLL", "CLR", "KLA", "KLS", "KLD", "STOP"]
RESOURCES = ["safety", "comfort", "objective", "a-priori lane", "energy", "crowdedness"]
BASELINES = ["mobil", "sm1", "utility"]
ROW_NAMES = {"driver": "driver", "cormp": "cormp", "mobil": "MOBIL", "sm1": "SM1", "utility": "utility"}
LAT_COLOURS = {"CLL": "#1f77b4", "CLR": "#d62728"}
MAN_COLOURS = {"CLL": "#1f77b4", "CLR": "#d62728", "KLA": "#2ca02c", "KLS": "#7f7f7f", "KLD": "#ff7f0e",
               "STOP": "#000000"}


def load_cycles(path: Path) -> list[dict]:
    rows = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError as exc:
                raise SystemExit(f"plot_replay: {path}:{n}: not JSON ({exc.msg})")
    if not rows:
        raise SystemExit(f"plot_replay: {path} has no cycles")
    for n, r in enumerate(rows, 1):
        if "t_s" not in r or "decision" not in r:
            raise SystemExit(f"plot_replay: {path}:{n}: missing t_s or decision")
    return rows


def lateral_of_decision(d: str) -> str:
    return d if d in ("CLL", "CLR") else "NLC"


def lateral_rows(cycles: list[dict]) -> dict[str, list[str]]:
    rows = {"driver": [c.get("driver_lat", "NLC") for c in cycles],
            "cormp": [lateral_of_decision(c["decision"]) for c in cycles]}
    for b in BASELINES:
        rows[b] = [c.get("baselines", {}).get(b, "NLC") for c in cycles]
    return rows


def runs(times: list[float], values: list[str], dt: float):
    """Contiguous runs of equal values: (value, start, duration)."""
    out = []
    i = 0
    n = len(values)
    while i < n:
        j = i
        while j + 1 < n and values[j + 1] == values[i]:
            j += 1
        end = times[j] + dt
        out.append((values[i], times[i], end - times[i]))
        i = j + 1
    return out


def cycle_dt(times: list[float]) -> float:
    if len(times) < 2:
        return 0.1
    diffs = sorted(b - a for a, b in zip(times, times[1:]) if b > a)
    return diffs[len(diffs) // 2] if diffs else 0.1


def plot_lateral(cycles, out: Path, title: str):
    t = [float(c["t_s"]) for c in cycles]
    dt = cycle_dt(t)
    rows = lateral_rows(cycles)
    order = ["driver", "cormp", "mobil", "sm1", "utility"]
    fig, ax = plt.subplots(figsize=(11, 3.4))
    min_w = 0.004 * (t[-1] + dt - t[0])  # a one-cycle decision stays visible on a long drive
    for k, name in enumerate(order):
        y = len(order) - 1 - k
        ax.broken_barh([(t[0], t[-1] + dt - t[0])], (y - 0.35, 0.7), facecolors="#eeeeee")
        for val, start, dur in runs(t, rows[name], dt):
            if val in LAT_COLOURS:
                ax.broken_barh([(start, max(dur, min_w))], (y - 0.35, 0.7), facecolors=LAT_COLOURS[val])
    # the driver's lane changes (rel-0 lane id change) as vertical lines
    for a, b in zip(cycles, cycles[1:]):
        if a.get("ego_lane_id") != b.get("ego_lane_id"):
            ax.axvline(float(b["t_s"]), color="#555555", lw=0.8, ls=":")
    ax.set_yticks(range(len(order)))
    ax.set_yticklabels([ROW_NAMES[n] for n in reversed(order)])
    ax.set_xlim(t[0], t[-1] + dt)
    ax.set_ylim(-0.6, len(order) - 0.4)
    ax.set_xlabel("time [s]")
    ax.set_title(title + "lateral decisions (dotted: the recorded lane changes)")
    ax.legend(handles=[Patch(color=LAT_COLOURS["CLL"], label="change left"),
                       Patch(color=LAT_COLOURS["CLR"], label="change right"),
                       Patch(color="#eeeeee", label="keep lane")],
              loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=3, frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def series(cycles, man: str, key: str, idx: int | None = None):
    """Per cycle value of maneuvers[man][key][idx], NaN where missing or infeasible."""
    out = []
    for c in cycles:
        m = c.get("maneuvers", {}).get(man)
        if not m or not m.get("feasible", False):
            out.append(math.nan)
            continue
        v = m.get(key)
        if idx is not None:
            v = v[idx] if isinstance(v, list) and len(v) > idx else None
        out.append(float(v) if isinstance(v, (int, float)) else math.nan)
    return out


def plot_resources(cycles, out: Path, title: str):
    t = [float(c["t_s"]) for c in cycles]
    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True, sharey=True)
    for j, res in enumerate(RESOURCES):
        ax = axes[j // 2][j % 2]
        for man in MANEUVERS:
            ax.plot(t, series(cycles, man, "mu", j), color=MAN_COLOURS[man], lw=1.1, label=man)
        ax.set_title(f"mu {res}", fontsize=10)
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    for row in axes:
        row[0].set_ylabel("mu")
    axes[0][0].legend(ncol=6, fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.15), frameon=False)
    fig.suptitle(title + "resources per maneuver (gaps: maneuver infeasible)", y=0.995)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_profit(cycles, out: Path, title: str):
    t = [float(c["t_s"]) for c in cycles]
    dt = cycle_dt(t)
    fig, (ax, axd) = plt.subplots(2, 1, figsize=(11, 5.5), sharex=True,
                                  gridspec_kw={"height_ratios": [4, 1]})
    for man in MANEUVERS:
        ax.plot(t, series(cycles, man, "V"), color=MAN_COLOURS[man], lw=1.2, label=man)
    ax.set_ylabel("profit V")
    ax.grid(alpha=0.3)
    ax.legend(ncol=6, fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    fig.suptitle(title + "profit per feasible maneuver, and the maneuver chosen")
    for val, start, dur in runs(t, [c["decision"] for c in cycles], dt):
        axd.broken_barh([(start, dur)], (0, 1), facecolors=MAN_COLOURS.get(val, "#bbbbbb"))
    fb = [c for c in cycles if int(c.get("fallback", 0)) != 0]
    if fb:
        axd.plot([float(c["t_s"]) for c in fb], [1.15] * len(fb), "v", color="#d62728", ms=3,
                 label="fallback")
        axd.legend(fontsize=7, loc="upper right", frameon=False)
    axd.set_yticks([0.5])
    axd.set_yticklabels(["chosen"])
    axd.set_ylim(0, 1.3)
    axd.set_xlabel("time [s]")
    axd.set_xlim(t[0], t[-1] + dt)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_speed(cycles, out: Path, title: str):
    t = [float(c["t_s"]) for c in cycles]
    fig, ax = plt.subplots(figsize=(11, 3.6))
    ax.plot(t, [float(c.get("ego_speed_mps", math.nan)) for c in cycles], color="black", lw=1.6,
            label="driver (recorded)")
    ax.plot(t, [float(c.get("target_speed_mps", math.nan)) for c in cycles], color="#9467bd", lw=1.2,
            label="cormp target")
    for b, col in zip(BASELINES, ["#8c564b", "#e377c2", "#17becf"]):
        ax.plot(t, [float(c.get("baseline_speed", {}).get(b, math.nan)) for c in cycles], color=col,
                lw=0.9, ls="--", label=f"{ROW_NAMES[b]} target")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.grid(alpha=0.3)
    ax.legend(ncol=5, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
    ax.set_title(title + "speed")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", help="a cormp-replay --out folder (holds cycles.jsonl)")
    ap.add_argument("--format", choices=["png", "svg"], default="png")
    ap.add_argument("--title", default=None, help="title prefix (default: the folder name)")
    a = ap.parse_args(argv)
    d = Path(a.dir)
    src = d / "cycles.jsonl"
    if not src.is_file():
        print(f"plot_replay: no {src} (run cormp-replay --out {d} LOG first)", file=sys.stderr)
        return 2
    cycles = load_cycles(src)
    title = (a.title if a.title is not None else d.name) + ": "
    written = []
    for name, fn in (("lateral", plot_lateral), ("resources", plot_resources), ("profit", plot_profit),
                     ("speed", plot_speed)):
        out = d / f"{name}.{a.format}"
        fn(cycles, out, title)
        written.append(str(out))
    print("plot_replay: wrote " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
