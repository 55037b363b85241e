"""SUMO closed loop, short runs: in the generated signalized grid the ego driven
by cormp stops at a red light and breaks no rule; on the generated motorway it
drives without a collision."""
from smoke_common import Checks, setup

setup(["libsumo", "sumolib"])
import cormp_bridge as cb  # noqa: E402
import sim_sumo as ss  # noqa: E402

c = Checks()
planner = cb.Planner(profile="regular", rate_hz=1.0 / ss.STEP_S)
m = ss.run("urban", 0, "cormp", planner, max_ego_s=240.0)
print("urban seed 0:", {k: v for k, v in m.items() if k != "decisions"}, m["decisions"])
c.check(m["arrived"] == 1 and m["dist_m"] > 150.0,
        f"the ego reached the end of its route ({m['dist_m']:.0f} m, turning at junctions)")
c.check(m["stopped_at_red"] >= 1, "the ego stopped at a red light")
c.check(m["collision"] == 0, "no collision")
c.check(m["red_light"] == 0, "no red-light violation")
c.check(m["crosswalk"] == 0, "never entered a crossing with a pedestrian on it")
c.check(m["rejected_inputs"] == 0, f"every perception message accepted ({m['fallbacks']} fallback decisions)")

m = ss.run("highway", 1, "cormp", planner, max_ego_s=40.0)
print("highway seed 1:", {k: v for k, v in m.items() if k != "decisions"}, m["decisions"])
c.check(m["collision"] == 0, "motorway: no collision")
c.check(m["speed_sum"] / max(m["steps"], 1) > 15.0, "motorway: the ego keeps up a motorway speed")
c.finish()
