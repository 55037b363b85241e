/*
 * cormp planner: context, output and the one entry point cormp_step().
 *
 * The core has no LCM, no clock, no I/O and no heap: the caller owns the
 * context (usually one static instance), passes the time in, and reads a
 * complete decision trace out. Same context state + same world + same time
 * gives the same output bytes.
 */
#ifndef CORMP_PLAN_H
#define CORMP_PLAN_H

#include <stdint.h>

#include "cormp/params.h"
#include "cormp/status.h"
#include "cormp/world.h"

/* Why a maneuver is not feasible: the first rule that rejected it, in the
 * order the rules are checked (this order). */
typedef enum {
    CORMP_REJ_NONE = 0,        /* feasible */
    CORMP_REJ_INPUT = 1,       /* the world snapshot was invalid: nothing is planned on it */
    CORMP_REJ_NO_LANE = 2,     /* the target lane does not exist (or ends within the maneuver; for a
                                  change into a lane other than the a-priori one, within the maneuver
                                  plus one more lane change distance: no way out of it before its end;
                                  for such a change that cannot be aborted, lc_abortable 0, within the
                                  change's own distance, the dwell and one more change) */
    CORMP_REJ_LANE_TYPE = 3,   /* target lane is a shoulder or emergency lane */
    CORMP_REJ_RESTRICTED = 4,  /* target lane is restricted (bus, HOV, closed) */
    CORMP_REJ_SOLID_LINE = 5,  /* a solid or double line (or road edge) would be crossed */
    CORMP_REJ_DWELL = 6,       /* another lateral decision too soon after the last one */
    CORMP_REJ_COMMITTED = 7,   /* a lane change in progress is held (no other lateral move) */
    CORMP_REJ_SPEED_LIMIT = 8, /* the speed profile would exceed the speed limit */
    CORMP_REJ_DYNAMICS = 9,    /* needs accel or jerk beyond the hard bounds */
    CORMP_REJ_RED_LIGHT = 10,  /* would cross a stop line on red (or unknown) */
    CORMP_REJ_AMBER_LIGHT = 11,/* would cross on amber although stopping is comfortable */
    CORMP_REJ_CROSSWALK = 12,  /* would enter a crosswalk with a pedestrian on or about to enter it */
    CORMP_REJ_COLLISION = 13,  /* inflated footprints overlap a predicted object (not for a trajectory
                                  that keeps a standing ego standing: the object moves into it or
                                  overlaps it already, and standing is all the ego can do) */
    CORMP_REJ_TTC = 14,        /* time to collision below ttc_min_s (the same exception) */
    CORMP_REJ_NUMERIC = 15,    /* V, a mu, the trajectory or a control point is not finite (a second
                                  line of defence behind validation: a NaN is never chosen) */
    CORMP_REJ_CUT_IN = 16,     /* a lane change the platform cannot abort (params.lc_abortable 0) would
                                  start with a vehicle in the target lane that is not wholly ahead of the
                                  ego less than its RSS distance behind the ego's rear; checked after
                                  TTC (numbered last to keep the other values) */
    CORMP_REJ_COUNT = 17
} cormp_reject_t;

/* Resource state from its mu (thresholds in params). */
typedef enum {
    CORMP_S_ACQUIRED = 0,
    CORMP_S_DESIRED = 1,
    CORMP_S_THREATENED = 2,
    CORMP_S_LOSS = 3,
    CORMP_S_COUNT = 4
} cormp_state_t;

/* Lateral mode of the planner across cycles. */
typedef enum {
    CORMP_LAT_KEEP = 0,       /* following a lane */
    CORMP_LAT_CHANGING = 1,   /* committed lane change toward target_lane_id */
    CORMP_LAT_ABORTING = 2,   /* lane change became unsafe: returning to the origin lane */
    CORMP_LAT_COUNT = 3
} cormp_lat_mode_t;

/* Why the decision is a fallback (0 = it is not). */
typedef enum {
    CORMP_FB_NONE = 0,
    CORMP_FB_INVALID_INPUT = 1,  /* the snapshot failed validation */
    CORMP_FB_NONE_FEASIBLE = 2,  /* no maneuver is feasible and the threat is ahead (or the keep-lane
                                    maneuvers fail another rule): STOP at a_min, the strongest braking */
    CORMP_FB_STALE_INPUT = 3,    /* set by the daemon / replay: an input is stale or missing */
    CORMP_FB_LEAST_BAD = 4,      /* no maneuver is feasible and the threat is not ahead (behind or beside):
                                    the keep-lane maneuver whose conflict comes latest, at its own
                                    acceleration (braking hard would not help, or make a rear-end worse) */
    CORMP_FB_COUNT = 5
} cormp_fallback_t;

#define CORMP_BEZIER_POINTS 4

typedef struct {
    uint8_t feasible;             /* 1 or 0 */
    uint8_t reject;               /* cormp_reject_t */
    double mu[CORMP_N_RESOURCES]; /* [0, 1]; 0 when infeasible */
    uint8_t state[CORMP_N_RESOURCES]; /* cormp_state_t */
    double value;                 /* V = sum w*mu; 0 when infeasible */
    double ttc_min_s;             /* smallest TTC over the horizon (1e3 if none); for a maneuver
                                     rejected COLLISION, over the objects checked up to the overlap */
    double min_gap_m;             /* smallest longitudinal gap to a same-lane object (1e3 if none) */
    double target_speed_mps;      /* speed at the end of the horizon */
    double accel_mps2;            /* commanded longitudinal acceleration (first segment) */
    double end_s_m;               /* distance travelled over the horizon */
    int8_t target_lane_rel;       /* lane reached at the end of the maneuver */
    /* Path as a cubic Bezier curve in the ego frame, control points P0..P3. */
    double ctrl_x_m[CORMP_BEZIER_POINTS];
    double ctrl_y_m[CORMP_BEZIER_POINTS];
} cormp_eval_t;

typedef struct {
    uint64_t cycle;               /* counts cormp_step calls since init */
    int64_t now_us;               /* time passed to cormp_step */
    int64_t world_utime_us;       /* the snapshot's utime */
    int32_t status;               /* cormp_status_t of the validation */
    uint8_t maneuver;             /* the decision, cormp_maneuver_t */
    uint8_t fallback;             /* cormp_fallback_t; 0 = normal decision */
    uint8_t lat_mode;             /* cormp_lat_mode_t after this cycle */
    int8_t target_lane_rel;       /* lane the decision drives to (relative index) */
    int32_t target_lane_id;       /* its perception id (-1 if unknown) */
    double target_speed_mps;
    double accel_cmd_mps2;        /* longitudinal acceleration of the decision */
    double margin;                /* V(decision) - V(runner-up); 1 if only one feasible, 0 on fallback;
                                     negative when a held lane change or the hysteresis keeps a
                                     decision that is not the argmax */
    int8_t runner_up;             /* maneuver with the second highest V, -1 if none */
    int8_t ap_lane_rel;           /* the a-priori lane used this cycle */
    uint8_t profile;              /* cormp_profile_t */
    double weights[CORMP_N_RESOURCES];
    uint16_t n_interacting;       /* objects selected by scenario recognition */
    cormp_eval_t eval[CORMP_N_MANEUVERS];
} cormp_output_t;

/* Samples of one predicted trajectory: horizon_s / dt_s + 1 must not exceed
 * this (cormp_params_validate checks it), e.g. 4 s at 0.05 s or 8 s at 0.1 s. */
#define CORMP_MAX_SAMPLES 81
#define CORMP_PATH_TAB 32

/* Scratch of one cycle, kept in the context so that cormp_step never uses the
 * heap and only a little stack. Private: layout may change between versions. */
typedef struct {
    uint16_t src;                 /* index into world.obj */
    uint8_t cls;                  /* cormp_obj_class_t */
    int8_t lane;                  /* world.lane index at t = 0, -1 if in none */
    int8_t lane_end;              /* world.lane index at the end of the horizon, -1 if none */
    uint8_t follower;             /* behind the ego and laterally overlapping it at t = 0 */
    uint8_t stopped;              /* |v| < 0.5 m/s */
    double hx, hy;                /* half extents of the axis-aligned box around the footprint */
    double hl, hw;                /* half length and half width of the footprint itself */
    double cos_h, sin_h;          /* its heading in ego axes */
    double unc0_m;                /* sigma_k * pos_std_m */
    double vx, vy;                /* ground velocity in ego axes */
    double weight;                /* crowdedness weight: class weight * exist_prob */
    double rss_rear_m, rss_front_m; /* its halves of the RSS distance as the rear / front car, at max(0, vx) */
    double xmin, xmax, ymin, ymax;/* bounds of the predicted centre over the horizon */
    double ctrl_x[CORMP_BEZIER_POINTS], ctrl_y[CORMP_BEZIER_POINTS]; /* predicted Bezier */
    double x[CORMP_MAX_SAMPLES], y[CORMP_MAX_SAMPLES]; /* centre at t = k * dt */
} cormp_pred_t;

typedef struct {
    double s[CORMP_MAX_SAMPLES];  /* distance travelled, m (x in the ego frame) */
    double v[CORMP_MAX_SAMPLES];  /* speed, m/s */
    double a[CORMP_MAX_SAMPLES];  /* acceleration applied on [k, k+1], m/s^2 */
    double y[CORMP_MAX_SAMPLES];  /* lateral position of the ego centre, m */
    int8_t lane[CORMP_MAX_SAMPLES]; /* world.lane index the ego centre is in, -1 if none */
    double lc_dist_m;             /* D: distance of the lateral transition */
    double a_lat_peak_mps2;
    double a_lon_peak_mps2;
    double mu_safety;             /* safety resource, computed with the collision/TTC pass */
    double slope_max;             /* steepest |dy/dx| of the lateral transition, in ego axes */
    double slope_lane;            /* the same across the lanes (the move relative to the origin lane) */
    double path_smax_m;           /* extent of the path table used for meeting points */
    double ytab[CORMP_PATH_TAB + 1]; /* path y at s = j * path_smax_m / CORMP_PATH_TAB */
    double ytab_lo, ytab_hi;      /* the smallest and largest ytab[j] */
    int8_t target_lane;           /* world.lane index the maneuver drives to */
    uint8_t dyn_fail;             /* the profile could not meet its goal within the hard bounds */
    int16_t col_k;                /* first sample of an overlap (rule COLLISION), -1 none */
    uint8_t threat_ahead;         /* the object of that overlap (or of the smallest TTC) is ahead */
} cormp_traj_t;

typedef struct {
    uint16_t n_samples;           /* samples per trajectory (horizon / dt + 1) */
    double m0;                    /* tan of the ego's heading relative to its lane (clamped to +-1 rad) */
    double g_unc[CORMP_MAX_SAMPLES]; /* growth of an object's position uncertainty at t = k * dt */
    double g_lat[CORMP_MAX_SAMPLES]; /* the same, capped laterally at growth_lat_max_m */
    double u[CORMP_MAX_SAMPLES];     /* Bezier parameter of sample k, k / (n - 1) */
    int8_t lane_of_rel[2 * CORMP_MAX_LANES + 1]; /* world.lane index of rel -8..+8, -1 none */
    int8_t ego_lane;              /* world.lane index of rel 0 */
    int8_t ap_lane;               /* world.lane index of the a-priori lane */
    uint8_t blocked[CORMP_MAX_LANES]; /* a stopped object ahead in that lane */
    double pace[CORMP_MAX_LANES];     /* the lane's limit, or the speed of the nearest vehicle ahead in it
                                         that the ego comes within crowd_ahead_m of over the horizon, m/s */
    uint8_t cw_occupied[CORMP_MAX_CROSSWALKS];
    uint16_t n_pred;
    cormp_pred_t pred[CORMP_MAX_OBJECTS];
    cormp_traj_t traj[CORMP_N_MANEUVERS];
    /* The keep-lane maneuvers' first path estimate and lead candidates, the
     * same for all four within a cycle: built once (est_valid), reused. */
    uint8_t est_valid;
    uint8_t est_curved;
    uint8_t est_nc;
    uint8_t est_idx[CORMP_MAX_OBJECTS];
    double est_d, est_smax, est_range, est_hx_max, est_lo, est_hi;
    double est_tab[CORMP_PATH_TAB + 1];
    double est_y[CORMP_MAX_SAMPLES];
    /* lateral "in the way" test of lead candidate c (est_idx order) at sample
     * k on the estimate's path, where the ego's front meets the object's
     * rear: 0 not computed yet, 1 in the way, 2 clear (shared by the four) */
    uint8_t est_lead_memo[CORMP_MAX_OBJECTS][CORMP_MAX_SAMPLES];
    /* over the estimate's candidates from position c on: the smallest x at
     * t = 0 and the smallest x travel over the horizon (their x at sample k
     * is at least est_sx0[c] + u_k est_sd[c]) */
    double est_sx0[CORMP_MAX_OBJECTS], est_sd[CORMP_MAX_OBJECTS];
    /* candidate c's lateral clearance needed on the estimate's path: the
     * ego's half width plus inflate_lat_m, or less when it is side by side
     * now (lead_margins()) */
    double est_hy_need[CORMP_MAX_OBJECTS];
    /* KLA's profile this cycle is also KLS's: at every sample either KLA's
     * target acceleration was 0 or the lead-following law was below both
     * targets (so KLS's trajectory is a copy of KLA's) */
    uint8_t kls_is_kla;
    /* trajectory m already built this cycle, together with the maneuver
     * it was grouped with (CLR with CLL; KLD and STOP with KLA) */
    uint8_t built[CORMP_N_MANEUVERS];
} cormp_scene_t;

/* Planner context: all state that persists across cycles. Owned by the
 * caller; treat the fields as private (read-only for diagnostics). It is
 * about 122 KB because of the scratch: make it static, not a stack local
 * of a small thread. */
typedef struct {
    cormp_params_t params;
    double weights[CORMP_N_RESOURCES];
    uint64_t cycle;
    int64_t last_now_us;          /* INT64_MIN before the first step */
    uint8_t has_last;
    uint8_t last_maneuver;
    uint8_t lat_mode;             /* cormp_lat_mode_t */
    int32_t lc_target_lane_id;    /* committed lane change target */
    int32_t lc_origin_lane_id;    /* where it started, for an abort */
    int64_t lc_start_us;
    int64_t last_lateral_us;      /* time of the last lateral decision (start or end of a change) */
    uint8_t has_lateral;
    uint8_t lc_crossed;           /* the ego is in the committed target lane */
    double lc_best_dist_m;        /* nearest lateral distance to the lane driven to (target, or origin
                                     when aborting) seen since the change or abort started */
    int64_t lc_progress_us;       /* last time that distance shrank by CORMP_LC_PROGRESS_M */
    uint32_t n_lc_expired;        /* commitments that expired without lateral progress (diagnostics) */
    uint8_t pending_params;       /* set_params waiting for the next cycle */
    cormp_params_t next_params;   /* applied at the start of the next step */
    cormp_scene_t scene;          /* scratch of the last cycle (private) */
} cormp_ctx_t;

/* Initialise ctx with params (copied). Validates params first: on error ctx
 * is left initialised with the defaults and the error is returned. */
CORMP_CHECK cormp_status_t cormp_init(cormp_ctx_t *ctx, const cormp_params_t *params);

/* Replace the parameters at run time (e.g. a profile switch). The lateral
 * commitment state is kept. Invalid params are refused and nothing changes. */
CORMP_CHECK cormp_status_t cormp_set_params(cormp_ctx_t *ctx, const cormp_params_t *params);

/* Validate a world snapshot without planning. */
CORMP_CHECK cormp_status_t cormp_world_validate(const cormp_world_t *w);

/* The checks cormp_world_validate applies to one element of a snapshot
 * (world.h lists them; NULL gives CORMP_ERR_NULL): CORMP_OK, or
 * CORMP_ERR_NOT_FINITE, CORMP_ERR_ENUM, CORMP_ERR_RANGE. What needs the whole
 * snapshot (counts, unique ids, one ego lane, the route) is left to
 * cormp_world_validate. */
CORMP_CHECK cormp_status_t cormp_ego_check(const cormp_ego_t *e);
CORMP_CHECK cormp_status_t cormp_object_check(const cormp_object_t *o);
CORMP_CHECK cormp_status_t cormp_lane_check(const cormp_lane_t *l);
CORMP_CHECK cormp_status_t cormp_light_check(const cormp_light_t *l);
CORMP_CHECK cormp_status_t cormp_crosswalk_check(const cormp_crosswalk_t *c);

/*
 * Run one planning cycle: scenario recognition, identification, evaluation,
 * decision. now_us must be strictly greater than the previous call's.
 *
 * Always fills *out (when out is non-NULL): on invalid input the decision is
 * the fallback (strongest allowed braking, CORMP_M_STOP) with out->fallback
 * and out->status set, and the returned status says why. Returns CORMP_OK on
 * a normal decision, also when that decision is the none-feasible fallback.
 */
CORMP_CHECK cormp_status_t cormp_step(cormp_ctx_t *ctx, const cormp_world_t *world, int64_t now_us,
                                      cormp_output_t *out);

/* Fill *out with a fallback decision for a cycle in which no world could be
 * planned on (stale or missing inputs in the daemon). Counts as a cycle. */
void cormp_fallback(cormp_ctx_t *ctx, int64_t now_us, uint8_t reason, cormp_output_t *out);

/* Names: "ttc", "red_light", ...; "acquired", ...; "keep", ... never NULL. */
const char *cormp_reject_str(int r);
const char *cormp_state_str(int s);
const char *cormp_lat_mode_str(int m);
const char *cormp_fallback_str(int f);

/* One-line human explanation of a decision into buf (always NUL-terminated,
 * truncated to len). Returns the number of characters written. */
int cormp_explain(const cormp_output_t *out, char *buf, int len);

#endif /* CORMP_PLAN_H */
