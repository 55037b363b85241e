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

typedef struct {
    /* timing */
    double rate_hz;              /* cycle rate, [1, 50], default 10 */
    double horizon_s;            /* prediction horizon, [3, 5], default 4 */
    double dt_s;                 /* prediction step, (0, 0.5], default 0.1 */

    /* feasibility: collision and TTC */
    double ttc_min_s;            /* hard TTC limit, default 2.0 */
    double inflate_lon_m;        /* footprint inflation, each end, default 0.5 */
    double inflate_lat_m;        /* footprint inflation, each side, default 0.3 */
    double min_exist_prob;       /* objects below are ignored, default 0.3 */
    double sigma_k;              /* footprints grow by sigma_k * pos_std_m, default 2 */
    double growth_mps;           /* footprints grow by growth_mps * t (prediction uncertainty), default 0.1 */

    /* safety resource: RSS longitudinal safe distance */
    double rss_response_s;       /* default 0.75 */
    double rss_accel_max_mps2;   /* default 3.5 */
    double rss_brake_min_mps2;   /* default 4 */
    double rss_brake_max_mps2;   /* default 8 */
    double safe_lat_m;           /* lateral clearance at which lateral safety is full, default 1.0 */
    double time_gap_s;           /* desired time gap to a lead vehicle, default 1.5 */
    double standstill_gap_m;     /* gap kept to a stopped lead or obstacle, default 4 */

    /* comfort resource */
    double comfort_lon_full_mps2;  /* mu = 1 at or below, default 1.0 */
    double comfort_lon_zero_mps2;  /* mu = 0 at or above, default 3.5 */
    double comfort_lat_full_mps2;  /* default 0.5 */
    double comfort_lat_zero_mps2;  /* default 2.0 */

    /* maneuver dynamics */
    double accel_mps2;           /* KLA acceleration, default 1.0 */
    double decel_mps2;           /* KLD deceleration, default 1.5 (positive number) */
    double stop_decel_mps2;      /* comfortable stop deceleration, default 2.0 */
    double a_min_mps2;           /* hard bound, default -6 */
    double a_max_mps2;           /* hard bound, default +4 */
    double jerk_min_mps3;        /* default -4 */
    double jerk_max_mps3;        /* default +2 */
    double lc_duration_s;        /* lane change duration, [3, 6], default 4 */
    double lc_dwell_s;           /* min time between lateral decisions, default 2 */
    double amber_decel_mps2;     /* on amber, stop if it needs at most this, default 3.0 */
    double speed_tol_mps;        /* allowed overshoot of the speed limit, default 0 */

    /* energy resource */
    double mass_kg;              /* default 1800 */

    /* a-priori lane resource */
    uint8_t ap_policy;           /* cormp_ap_policy_t, default keep-right */
    double ap_lanes_zero;        /* mu = 0 at this many lane widths off, default 2 */
    double ap_urgent_m;          /* route distance under which the a-priori pull doubles, default 300 */

    /* crowdedness resource */
    double crowd_ahead_m;        /* window ahead of the ego's predicted path, default 60 */
    double crowd_behind_m;       /* window behind, default 30 */
    double crowd_ref;            /* weighted count at which mu = 0, default 6 */

    /* resource states */
    double state_acquired;       /* mu >= this: acquired, default 0.75 */
    double state_desired;        /* mu >= this: desired, default 0.5 */
    double state_threatened;     /* mu >= this: threatened, else loss, default 0.25 */

    /* decision */
    uint8_t profile;             /* cormp_profile_t */
    uint8_t rank[6];             /* custom ranking: rank[resource] in 1..6, a permutation */
    double tie_eps;              /* profits within tie_eps are ties, default 1e-9 */
    double hysteresis;           /* a new lateral decision must beat the current one by this, default 0.02 */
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
