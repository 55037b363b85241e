"""highway-env closed loop, a few short episodes: cormp's decisions reach the
simulator through libcormp_bridge.so and drive the ego without a collision."""
from smoke_common import Checks, setup

setup(["highway_env", "gymnasium"])
import cormp_bridge as cb  # noqa: E402
import sim_highway as sh  # noqa: E402

# Seed 9 has a lane change of cormp's in its first 20 s.
SEEDS = [0, 1, 9]
c = Checks()
planner = cb.Planner(profile="regular", rate_hz=5.0)
total_lat = total_lc = total_speed_changes = 0
for seed in SEEDS:
    m = sh.run_episode("highway-v0", seed, "cormp", planner, policy_hz=5, duration=20.0)
    cnt = planner.counters()
    print(f"highway-v0 seed {seed}: {m['steps']} steps, collision {m['collision']}, lane changes "
          f"{m['lane_changes']}, mean speed {m['speed_sum'] / max(m['steps'], 1):.1f} m/s, "
          f"decisions {m['decisions']}")
    c.check(m["completed"] == 1 and m["steps"] >= 95, f"seed {seed}: the 20 s episode ran to its end")
    c.check(m["collision"] == 0, f"seed {seed}: no collision")
    c.check(cnt["cycles"] == m["steps"], f"seed {seed}: one planning cycle per decision step")
    c.check(sum(cnt["rejected"].values()) == 0,
            f"seed {seed}: every perception message accepted ({cnt['fallbacks']} fallback decisions)")
    total_lat += m["applied_lateral"]
    total_lc += m["lane_changes"]
    total_speed_changes += m["applied_speed"]
c.check(total_speed_changes > 0, f"cormp's speed decisions were applied ({total_speed_changes} FASTER/SLOWER/STOP)")
c.check(total_lc > 0 or total_lat > 0, f"cormp changed lanes ({total_lc} lane changes, {total_lat} issued)")

# The bridge refuses a malformed message and counts it, as the daemon does.
planner.reset()
st = planner.lib.cormp_bridge_handle(cb.CH_EGO, b"\x00" * 12, 12, sh.EPOCH_US)
c.check(st < 0 and planner.counters()["rejected"]["CORMP_EGO"] == 1,
        "a truncated ego message is rejected and counted")
man, _ = planner.step(sh.EPOCH_US)
c.check(man.fallback != 0 and man.maneuver == cb.M_STOP,
        "without valid inputs the decision is the STOP fallback")
c.finish()
