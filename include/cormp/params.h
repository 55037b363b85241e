/*
 * cormp planner parameters: one struct, SI units in every name, defaults
 * from DESIGN section 2 in cormp_params_default(). The daemon's config file
 * and flags, the log player and the simulator bridges all fill this struct.
 */
#ifndef CORMP_PARAMS_H
#define CORMP_PARAMS_H

#include <stdint.h>

#include "cormp/status.h"

/* The six maneuvers, in the order used by every per-maneuver array. */
typedef enum {
    CORMP_M_CLL = 0,  /* change lane left */
    CORMP_M_CLR = 1,  /* change lane right */
    CORMP_M_KLA = 2,  /* keep lane, accelerate */
    CORMP_M_KLS = 3,  /* keep lane, same speed */
    CORMP_M_KLD = 4,  /* keep lane, decelerate */
    CORMP_M_STOP = 5, /* stop (before the relevant obstacle / line, else comfortably) */
    CORMP_N_MANEUVERS = 6
} cormp_maneuver_t;

/* The six resources, in the order used by every per-resource array. */
typedef enum {
    CORMP_R_SAFETY = 0,
    CORMP_R_COMFORT = 1,
    CORMP_R_OBJECTIVE = 2,
    CORMP_R_APRIORI = 3,
    CORMP_R_ENERGY = 4,
    CORMP_R_CROWDEDNESS = 5,
    CORMP_N_RESOURCES = 6
} cormp_resource_t;

typedef enum {
    CORMP_PROFILE_REGULAR = 0,
    CORMP_PROFILE_AGGRESSIVE = 1,
    CORMP_PROFILE_FUEL_EFFICIENT = 2,
    CORMP_PROFILE_CUSTOM = 3,
    CORMP_PROFILE_COUNT = 4
} cormp_profile_t;

/* What the a-priori lane is when no route is given. */
typedef enum {
    CORMP_AP_KEEP_RIGHT = 0, /* rightmost unrestricted driving lane (keep-right rule) */
    CORMP_AP_CURRENT = 1,    /* the lane the ego is in */
    CORMP_AP_COUNT = 2
} cormp_ap_policy_t;

/*
 * Every parameter, its unit, what it does and where its default comes from.
 * "DESIGN" is the project's design table (section 2); formulas are those the
 * core applies (src/core/<phase>.c repeats them next to the code).
 */
typedef struct {
    /* ---- timing ---- */
    double rate_hz;              /* Hz, [1, 50], default 10: the caller's cycle rate (the daemon's loop; the
                                    core only stores it). Autoware and Apollo planners run at 10 Hz. */
    double horizon_s;            /* s, [3, 5], default 4: prediction horizon T of every trajectory.
                                    Paper: tactical horizon 3-5 s. */
    double dt_s;                 /* s, (0, 0.5], default 0.1: sample step; horizon_s / dt_s + 1 must not
                                    exceed CORMP_MAX_SAMPLES (81). */

    /* ---- feasibility: collision and TTC (identification.c) ---- */
    double ttc_min_s;            /* s, default 2.0: a maneuver is rejected TTC when, at any sample, an object
                                    laterally in its path (footprints + inflate_lat_m) has
                                    TTC = modified TTC (gap, closing speed, the ego's own braking) below this.
                                    SUMO's safety device flags TTC < 3 s; 2 s is the hard limit. */
    double inflate_lon_m;        /* m, default 0.5: object footprints grow by this at each end for the
                                    collision test; also the margin before a stop line or crosswalk. */
    double inflate_lat_m;        /* m, default 0.3: object footprints grow by this at each side (collision
                                    test; lateral overlap for TTC and lead detection). DESIGN. */
    double min_exist_prob;       /* [0, 1], default 0.3: objects with a lower existence probability are
                                    ignored (not selected, not counted). */
    double sigma_k;              /* -, default 2: footprints grow by sigma_k * pos_std_m (2-sigma) in the
                                    collision test and gaps shrink by it in the safety resource. */
    double growth_mps;           /* m/s, default 0.1: and by growth_mps * t (prediction uncertainty growing
                                    with the look-ahead time t). */
    double growth_lat_max_m;     /* m, [0, 5], default 0.1: the lateral part of that growth is at most this
                                    (collision test and mu_lat): an object predicted along its lane does not
                                    wander sideways as its longitudinal uncertainty grows (lane changes are
                                    predicted explicitly), and with the full 0.4 m at 4 s two wide vehicles
                                    in adjacent 3.5 m lanes (NGSIM US-101) overlapped. The lateral
                                    collision margin is inflate_lat_m + sigma_k pos_std_m + min(growth_mps t,
                                    growth_lat_max_m): 0.6 m at most with the defaults and pos_std 0.1 m.
                                    An object side by side with the ego now and laterally clear of it by c
                                    less than that has the margin c / 2 (the present cannot be planned away;
                                    a maneuver that halves c collides). */

    /* ---- safety resource: RSS (evaluation.c, computed in identification.c) ---- */
    double rss_response_s;       /* s, default 0.75 (ad-rss-lib tests use 0.5-1): rho in
                                    d_RSS = v_r rho + a_acc rho^2 / 2 + (v_r + rho a_acc)^2 / (2 b_min)
                                            - v_f^2 / (2 b_max), d_RSS >= 0; v_r the rear, v_f the front vehicle. */
    double rss_accel_max_mps2;   /* m/s^2, default 3.5 (ad-rss-lib): a_acc, rear vehicle's worst-case accel. */
    double rss_brake_min_mps2;   /* m/s^2, default 4 (ad-rss-lib): b_min, rear vehicle's guaranteed braking. */
    double rss_brake_max_mps2;   /* m/s^2, default 8 (ad-rss-lib): b_max, front vehicle's hardest braking. */
    double safe_lat_m;           /* m, default 1.0: mu_lat = clamp(lateral clearance / safe_lat_m); safety
                                    at a sample is max(mu_lon = gap / d_RSS, mu_lat). */
    double time_gap_s;           /* s, default 1.5: desired gap to a lead d_des = time_gap_s v + standstill_gap_m
                                    in the lead-following law of every keep-lane profile (the usual ACC gap). */
    double standstill_gap_m;     /* m, default 4: gap kept at standstill behind a stopped lead or obstacle
                                    (STOP's stop point is its rear minus this). */

    /* ---- comfort resource: mu_lin(x) = 1 at x <= full, 0 at x >= zero, linear between;
     *      mu = min(mu_lin(peak |a_lon|), mu_lin(peak |a_lat|)), a_lat = v^2 |y''| on the path.
     *      Sources: Bae et al. occupant preference (paper ref.), Autoware lane change limits. ---- */
    double comfort_lon_full_mps2;  /* m/s^2, default 1.0 */
    double comfort_lon_zero_mps2;  /* m/s^2, default 3.5 */
    double comfort_lat_full_mps2;  /* m/s^2, default 0.5 */
    double comfort_lat_zero_mps2;  /* m/s^2, default 2.0 */

    /* ---- maneuver dynamics (identification.c) ---- */
    double accel_mps2;           /* m/s^2, default 1.0: KLA target a = min(accel_mps2, 1/s (v_lim - v)); also a
                                    lane change into a free lane. Must be <= a_max_mps2. */
    double decel_mps2;           /* m/s^2 (positive), default 1.5: KLD without a slower lead; the weakest KLD
                                    braking when matching a slower lead. */
    double stop_decel_mps2;      /* m/s^2 (positive), default 2.0: STOP's braking when there is no stop point
                                    (with one: v^2 / 2d, ramp-corrected, at most |a_min|). */
    double a_min_mps2;           /* m/s^2, default -6 (Apollo planning flags): hard bound, rule DYNAMICS; also
                                    the fallback's braking command. */
    double a_max_mps2;           /* m/s^2, default +4 (Apollo): hard bound, rule DYNAMICS. */
    double jerk_min_mps3;        /* m/s^3, default -4 (Apollo): every profile ramps its acceleration by at
                                    most jerk * dt per sample, so the jerk bounds hold by construction. */
    double jerk_max_mps3;        /* m/s^3, default +2 (Apollo) */
    double lc_duration_s;        /* s, [3, 6], default 6: duration of the lateral transition; the path's
                                    D is the distance covered in it, peak a_lat ~ 6 dy / T^2 = 0.58 m/s^2 for a
                                    3.5 m lane at 6 s. DESIGN proposed 4 s (3-6 s): at 4 s the peak is 1.3 m/s^2,
                                    a Threatened comfort with the anchors above, and then no lane change ever
                                    beats keeping the lane in the Regular profile (not even returning right
                                    after passing). 6 s is within Autoware's lateral-acceleration-limited
                                    changes (0.3-0.5 m/s^2) and the upper range of human changes (3.5-6.5 s). */
    double lc_dwell_s;           /* s, default 2 (highway-env 1 s decision delay; Apollo 3 s freeze): no other
                                    lateral decision within this time after a change completes or aborts
                                    (rule DWELL). */
    double lc_timeout_factor;    /* -, [1, 10], default 1.5: a committed lane change (or its abort) expires
                                    when the ego has made no lateral progress toward the lane it is driving to
                                    (its centre 0.25 m nearer than at the last progress) for
                                    lc_timeout_factor * lc_duration_s (9 s by default): lat_mode goes back
                                    to KEEP and the dwell starts, so the next decision is a fresh one. This
                                    is what a controller that refuses the change, or a recorded drive
                                    replayed open loop, gets instead of a change held for ever. 1.5: a
                                    change that is not under way half a duration after it should have
                                    ended is not being driven. */
    double lc_abortable;         /* -, 0 or 1, default 1: 1 when the platform can return to the origin lane
                                    during a change (an infeasible change is then aborted); 0 when it
                                    completes every change it has begun (SUMO's lane changes). With 0 no
                                    abort is planned: a committed change is held to its end, also when it
                                    becomes infeasible (the decision stays the change, with its own
                                    profile), and a change is only started with every vehicle in the
                                    target lane that is not wholly ahead of the ego at least its RSS
                                    distance behind the ego's rear (rule CUT_IN): a new follower may brake
                                    to let the ego in rather than pass it, and then no abort gets the ego
                                    out of its way; and into a lane that ends (other than the a-priori
                                    one) only when it goes on past the change's own end, the dwell and
                                    a change back out (rule NO_LANE): else a change started at the
                                    margin of that rule fails it a cycle later and is held into a lane
                                    the ego cannot leave before its end. */
    double amber_decel_mps2;     /* m/s^2, default 3.0: on amber, crossing the line is rejected (AMBER_LIGHT)
                                    when stopping before it needs at most this (v^2 / 2d). */
    double speed_tol_mps;        /* m/s, default 0: allowed overshoot of the speed limit (rule SPEED_LIMIT). */

    /* ---- energy resource: dE = m (v_b^2 - v_0^2) / 2 when v_b > v_0 = max(v_a, v_keep), else 0;
     *      mu = 1 - dE / (m v_lim^2 / 2); v_keep is the speed the reached lane lets the ego keep
     *      (the nearest lead's speed, or the limit): kinetic energy that will have to be braked
     *      away is charged, getting up to the lane's speed is not (see evaluation.c for why).
     *      (The paper prints m (v_b - v_a)^2 / 2, not a kinetic energy change.)
     *      m cancels in mu; it is kept so that dE has its unit. ---- */
    double mass_kg;              /* kg, default 1800 (a mid-size car, DESIGN) */

    /* ---- a-priori lane resource: mu = 1 - |y(L_ap) - y(reached lane)| / (ap_lanes_zero lane widths) ---- */
    uint8_t ap_policy;           /* cormp_ap_policy_t, default keep-right: without a route, L_ap is the
                                    rightmost unrestricted driving lane that is not blocked by a stopped object
                                    ahead (this is what brings the ego back right after passing, the paper's
                                    "altruistic" CLR); CURRENT: the ego's lane. */
    double ap_lanes_zero;        /* lane widths, default 2: mu = 0 this many widths away from L_ap. */
    double ap_pass_margin_mps;   /* m/s, default 4: keep right except to pass: without a route, a lane whose
                                    pace (the lane's limit, or the speed of the nearest vehicle ahead in it
                                    that the ego would come within crowd_ahead_m of over the horizon) is more
                                    than this below the best lane's pace is skipped for L_ap, as a lane with
                                    a stopped vehicle ahead is (paper: the Regular driver passes slower
                                    vehicles, then returns right). */
    double ap_urgent_m;          /* m, default 300: when a valid route needs L_ap within this distance
                                    (route.dist_to_required_m), the pull doubles (denominator halved). */

    /* ---- crowdedness resource: mu = 1 - min(1, weighted count / crowd_ref), counting objects
     *      predicted in the reached lane within [-crowd_behind_m, +crowd_ahead_m] of the ego's end
     *      position; weight = class weight (truck 2, car 1, two-wheeler/pedestrian 0.5) * exist_prob.
     *      The two windows are also the recognition margins behind and ahead. ---- */
    double crowd_ahead_m;        /* m, default 60 */
    double crowd_behind_m;       /* m, default 30 */
    double crowd_ref;            /* objects, default 6: weighted count at which mu = 0 */

    /* ---- resource states: mu >= acquired ACQUIRED, >= desired DESIRED, >= threatened
     *      THREATENED, else LOSS (DESIGN; paper: high mu acquired, low threatened or lost) ---- */
    double state_acquired;       /* default 0.75 */
    double state_desired;        /* default 0.5 */
    double state_threatened;     /* default 0.25 */

    /* ---- decision (decision.c) ---- */
    uint8_t profile;             /* cormp_profile_t, default REGULAR; the built-in ranks replace rank[] */
    uint8_t rank[6];             /* rank[resource] in 1..6, a permutation; used as given for CUSTOM.
                                    Weights: Rank Order Centroid w = (1/6) sum_{j=rank..6} 1/j (paper). */
    double tie_eps;              /* -, default 1e-9: profits within this are ties, broken by the order
                                    KLS, KLA, KLD, CLR, CLL, STOP. */
    double hysteresis;           /* -, default 0.02: a lane change must beat the best non-lateral maneuver's
                                    V by this to start. */
} cormp_params_t;

/* Fill p with the documented defaults (Regular profile). */
void cormp_params_default(cormp_params_t *p);

/* Check every field of p: finite, in range, rank a permutation for custom.
 * Returns CORMP_OK or CORMP_ERR_CONFIG/CORMP_ERR_NOT_FINITE/CORMP_ERR_NULL;
 * when non-NULL, *bad_field is set to the name of the first bad field. */
CORMP_CHECK cormp_status_t cormp_params_validate(const cormp_params_t *p, const char **bad_field);

/* The resource ranking of a built-in profile: rank[resource] in 1..6.
 * Returns CORMP_ERR_ENUM for CUSTOM or an unknown profile. */
CORMP_CHECK cormp_status_t cormp_profile_rank(uint8_t profile, uint8_t rank[6]);

/* Rank Order Centroid weights: w[r] = (1/n) * sum_{j=rank[r]}^{n} 1/j, n = 6.
 * rank must be a permutation of 1..6 (CORMP_ERR_RANGE otherwise). */
CORMP_CHECK cormp_status_t cormp_roc_weights(const uint8_t rank[6], double w[6]);

/* Name tables, never NULL: "CLL", "SAFETY", "REGULAR", ... and their parsers
 * (return -1 for an unknown name; case-insensitive). */
const char *cormp_maneuver_str(int m);
const char *cormp_resource_str(int r);
const char *cormp_profile_str(int p);
int cormp_profile_parse(const char *s);

#endif /* CORMP_PARAMS_H */
