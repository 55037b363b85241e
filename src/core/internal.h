/*
 * Private interface between the phases of the cormp core. Not installed;
 * the core tests include it to check each phase on its own.
 */
#ifndef CORMP_CORE_INTERNAL_H
#define CORMP_CORE_INTERNAL_H

#if defined(__SSE2__) && !defined(CORMP_NO_SIMD)
#include <emmintrin.h>
#endif

#include "cormp/cormp.h"

/* Fixed design constants (not parameters: they shape the models, not the
 * behaviour a user tunes). Each is explained where it is used. */
#define CORMP_STOPPED_MPS 0.5      /* an object slower than this is "stopped" */
#define CORMP_STANDING_M 0.25      /* an ego slower than CORMP_STOPPED_MPS whose trajectory travels at most
                                      this over the horizon is standing (rule_objects) */
#define CORMP_CW_INFLATE_M 0.5     /* crosswalk span inflation for occupancy */
#define CORMP_LC_SLOPE_MAX 0.3     /* steepest lane change path slope dy/dx (about 17 deg) */
#define CORMP_SPEED_GAIN 1.0       /* 1/s: a = gain * (v_target - v) near a target speed */
#define CORMP_FOLLOW_KV 0.6        /* 1/s: speed term of the lead-following law */
#define CORMP_FOLLOW_KG 0.2        /* 1/s^2: gap term of the lead-following law */
#define CORMP_LAT_TURN_MPS 0.5     /* lateral speed relative to its lane above which an object changes
                                      lane: a lane change moves at 0.6-1 m/s; 0.05 rad of heading noise
                                      at 15 m/s (NGSIM US-101) is 0.75 m/s in vy; at 0.3 m/s such
                                      noise was predicted as drifts into the ego lane */
#define CORMP_CENTRE_TOL_M 0.5     /* a lane change is complete within this of the centre */
#define CORMP_STOP_ITER 8          /* bounded iterations of the stop deceleration */
#define CORMP_FAR 1e3              /* "none" for ttc_min_s and min_gap_m */
#define CORMP_LC_PROGRESS_M 0.25   /* lateral progress that renews a lane change commitment */

/* A hot function the compiler should inline at every call even where its
 * size would make it decline (a per-sample step called from three loops):
 * its state is then kept in registers, not in memory. */
#if defined(__GNUC__)
#define CORMP_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define CORMP_ALWAYS_INLINE static inline
#endif

static inline double cormp_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}
static inline double cormp_min(double a, double b) { return a < b ? a : b; }
static inline double cormp_max(double a, double b) { return a > b ? a : b; }
static inline double cormp_abs(double a) { return a < 0.0 ? -a : a; }

/* The two halves of the RSS distance of identification.c:
 * d = max(0, cormp_rss_rear(v_rear) - cormp_rss_front(v_front)), the same
 * operations in the same order as one expression (so tabulated halves give
 * the same bits). */
static inline double cormp_rss_rear(const cormp_params_t *p, double v_rear)
{
    double rho = p->rss_response_s;
    double vr = v_rear + rho * p->rss_accel_max_mps2;
    return v_rear * rho + 0.5 * p->rss_accel_max_mps2 * rho * rho + vr * vr / (2.0 * p->rss_brake_min_mps2);
}
static inline double cormp_rss_front(const cormp_params_t *p, double v_front)
{
    return v_front * v_front / (2.0 * p->rss_brake_max_mps2);
}

/* Two doubles at a time (the path table, an object's bounds): SSE2's packed
 * operations where the target has them (every x86-64), else a pair of
 * scalars. Either way each lane is the scalar operation on its own value
 * (IEEE, no contraction), and v2_min / v2_max are a < b ? a : b and
 * a > b ? a : b per lane (MINPD, MAXPD), so what is computed two at a time
 * has the same bits as one at a time (CORMP_NO_SIMD builds the scalar pair
 * everywhere, to check that). */
#if defined(__SSE2__) && !defined(CORMP_NO_SIMD)
typedef __m128d v2_t;
static inline v2_t v2_splat(double a) { return _mm_set1_pd(a); }
static inline v2_t v2_pair(double a0, double a1) { return _mm_set_pd(a1, a0); }
static inline v2_t v2_add(v2_t a, v2_t b) { return _mm_add_pd(a, b); }
static inline v2_t v2_sub(v2_t a, v2_t b) { return _mm_sub_pd(a, b); }
static inline v2_t v2_mul(v2_t a, v2_t b) { return _mm_mul_pd(a, b); }
static inline v2_t v2_div(v2_t a, v2_t b) { return _mm_div_pd(a, b); }
static inline v2_t v2_min(v2_t a, v2_t b) { return _mm_min_pd(a, b); }
static inline v2_t v2_max(v2_t a, v2_t b) { return _mm_max_pd(a, b); }
static inline void v2_store(double *dst, v2_t a) { _mm_storeu_pd(dst, a); }
static inline v2_t v2_load(const double *src) { return _mm_loadu_pd(src); }
static inline double v2_first(v2_t a) { return _mm_cvtsd_f64(a); }
static inline double v2_second(v2_t a) { return _mm_cvtsd_f64(_mm_unpackhi_pd(a, a)); }
#else
typedef struct {
    double x0, x1;
} v2_t;
static inline v2_t v2_splat(double a)
{
    v2_t r;
    r.x0 = a;
    r.x1 = a;
    return r;
}
static inline v2_t v2_pair(double a0, double a1)
{
    v2_t r;
    r.x0 = a0;
    r.x1 = a1;
    return r;
}
static inline v2_t v2_add(v2_t a, v2_t b)
{
    return v2_pair(a.x0 + b.x0, a.x1 + b.x1);
}
static inline v2_t v2_sub(v2_t a, v2_t b)
{
    return v2_pair(a.x0 - b.x0, a.x1 - b.x1);
}
static inline v2_t v2_mul(v2_t a, v2_t b)
{
    return v2_pair(a.x0 * b.x0, a.x1 * b.x1);
}
static inline v2_t v2_div(v2_t a, v2_t b)
{
    return v2_pair(a.x0 / b.x0, a.x1 / b.x1);
}
static inline v2_t v2_min(v2_t a, v2_t b)
{
    return v2_pair(a.x0 < b.x0 ? a.x0 : b.x0, a.x1 < b.x1 ? a.x1 : b.x1);
}
static inline v2_t v2_max(v2_t a, v2_t b)
{
    return v2_pair(a.x0 > b.x0 ? a.x0 : b.x0, a.x1 > b.x1 ? a.x1 : b.x1);
}
static inline void v2_store(double *dst, v2_t a)
{
    dst[0] = a.x0;
    dst[1] = a.x1;
}
static inline v2_t v2_load(const double *src)
{
    return v2_pair(src[0], src[1]);
}
static inline double v2_first(v2_t a)
{
    return a.x0;
}
static inline double v2_second(v2_t a)
{
    return a.x1;
}
#endif

/* ---- lanes (recognition.c) ---- */
/* Centre line at x (the polynomial evaluated at x clamped to the lane's
 * span), its slope and second derivative. Inline: called per sample. */
static inline double cormp_lane_y(const cormp_lane_t *l, double x)
{
    double t = cormp_clamp(x, l->x_start_m, l->x_end_m);
    return l->c[0] + t * (l->c[1] + t * (l->c[2] + t * l->c[3]));
}
static inline double cormp_lane_dy(const cormp_lane_t *l, double x)
{
    double t = cormp_clamp(x, l->x_start_m, l->x_end_m);
    return l->c[1] + t * (2.0 * l->c[2] + 3.0 * t * l->c[3]);
}
static inline double cormp_lane_ddy(const cormp_lane_t *l, double x)
{
    double t = cormp_clamp(x, l->x_start_m, l->x_end_m);
    return 2.0 * l->c[2] + 6.0 * t * l->c[3];
}
int cormp_lane_at(const cormp_world_t *w, double x, double y); /* lane index containing (x, y), -1 */
int cormp_lane_of_rel(const cormp_scene_t *sc, int rel);    /* lane index, -1 if none */
int cormp_lane_really_ends(const cormp_world_t *w, int lane);

/* ---- phase 1: scenario recognition (recognition.c) ---- */
void cormp_recognise(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc);
/* a-priori lane index (see recognition.c for the policy) */
int cormp_apriori_lane(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc);

/* ---- phase 2: identification (identification.c) ---- */
/* Lateral decision context passed to feasibility. */
typedef struct {
    uint8_t dwell_active;     /* a lateral decision happened less than lc_dwell_s ago */
    int8_t committed;         /* -1 none, else the maneuver held (CLL/CLR), or CORMP_M_KLS when
                                 the ego is crossing/centring (all lateral options held) */
    double t_lat_s;           /* duration of the lateral transition planned this cycle: lc_duration_s,
                                 or what is left of a committed change (at least lc_duration_s / 3) */
} cormp_lat_ctx_t;

/* Identify maneuver m into evals[m] (evals[0..m-1] are this cycle's earlier results). */
void cormp_identify(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m,
                    const cormp_lat_ctx_t *lat, cormp_eval_t evals[CORMP_N_MANEUVERS]);
/* Build the longitudinal profile and the path of maneuver m into sc->traj[m].
 * Returns 0, or a cormp_reject_t found while building (NO_LANE, DYNAMICS). */
int cormp_build_trajectory(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m,
                           int target_lane, double t_lat_s);
/* RSS minimum safe longitudinal distance, rear vehicle at v_rear, front at v_front. */
double cormp_rss_distance(const cormp_params_t *p, double v_rear, double v_front);

/* ---- phase 3: evaluation (evaluation.c) ---- */
double cormp_mu_linear_down(double x, double full, double zero); /* 1 at <= full, 0 at >= zero */
double cormp_mu_comfort(const cormp_params_t *p, double a_lon_peak, double a_lat_peak);
double cormp_mu_objective(double dist_m, double v_end, double v_pot, double v_ref, double horizon_s,
                          double accel_mps2);
double cormp_mu_apriori(const cormp_params_t *p, double lateral_dist_m, double lane_width_m, int urgent);
double cormp_mu_energy(const cormp_params_t *p, double v_start, double v_end, double v_keep, double v_limit);
double cormp_mu_crowd(const cormp_params_t *p, double weighted_count);
double cormp_mu_safety_pair(const cormp_params_t *p, double gap_lon_m, double d_rss_m, double clear_lat_m);
uint8_t cormp_state_of(const cormp_params_t *p, double mu);
void cormp_evaluate(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc, int m,
                    const double weights[CORMP_N_RESOURCES], cormp_eval_t *ev);

/* ---- phase 4: decision (decision.c) ---- */
/* Preference order for ties: index 0 preferred. */
extern const uint8_t cormp_tie_order[CORMP_N_MANEUVERS];
void cormp_decide(cormp_ctx_t *ctx, const cormp_world_t *w, int64_t now_us, cormp_output_t *out);
/* Start the progress watch of a lane change or abort toward lane lane_id. */
void cormp_lat_watch_start(cormp_ctx_t *ctx, const cormp_world_t *w, int64_t now_us, int32_t lane_id);

/* ---- validation (validate.c) ---- */
cormp_status_t cormp_world_check(const cormp_world_t *w);

/* ---- step.c ---- */
void cormp_fill_fallback(const cormp_ctx_t *ctx, uint8_t reason, int32_t status, cormp_output_t *out);
/* A maneuver with a number that is not finite becomes infeasible (REJ_NUMERIC), its figures zeroed. */
void cormp_guard_numeric(const cormp_scene_t *sc, int m, cormp_eval_t *e);

#endif /* CORMP_CORE_INTERNAL_H */
