/*
 * Phase 2, identification (paper, "Methodology"): for each maneuver the
 * ego's most plausible trajectory over the horizon, then its feasibility.
 *
 * Longitudinal profile. Samples every dt over the horizon; the acceleration
 * a_k held on [t_k, t_k+1] moves from the previous one toward the maneuver's
 * target acceleration by at most jerk_min_mps3 * dt .. jerk_max_mps3 * dt, so
 * the jerk bounds hold by construction (a_-1 = ego.accel clamped to
 * [a_min, a_max]). A speed never goes below 0 (the ego holds at standstill).
 * Target accelerations (cap = speed limit of the lane the maneuver drives in;
 * for a lane change the lower of the two lanes' limits):
 *   KLA  min(accel_mps2, g (cap - v))            g = CORMP_SPEED_GAIN, 1/s
 *   KLS  0
 *   KLD  with a slower lead: -b while v > v_lead, b = (v - v_l)^2 / (2 (gap - d_des))
 *        clamped to [decel_mps2, |a_min|]; then min(0, follow); no slower lead: -decel_mps2
 *   STOP -b with b = v^2 / (2 d) for the nearest stop point at distance d (red, amber or
 *        unknown stop line; occupied crosswalk; stopped object in the lane minus
 *        standstill_gap_m; end of the lane), else stop_decel_mps2; b is raised in at most
 *        CORMP_STOP_ITER steps when the jerk-limited ramp overshoots, and the maneuver is
 *        rejected DYNAMICS if it would need more than |a_min|
 *   CLL/CLR  min(accel, g (cap - v)) when the target lane has no slower lead within
 *        crowd_ahead_m, else min(0, g (cap - v))
 * and for every maneuver min(target, follow), the lead-following law
 *   d_des = time_gap_s v + standstill_gap_m
 *   follow = kv (v_l - v) + kg (gap - d_des), and <= -(v - v_l)^2 / (2 (gap - d_des)) when
 *            v > v_l and gap > d_des            kv = CORMP_FOLLOW_KV, kg = CORMP_FOLLOW_KG
 * against the nearest object ahead that overlaps the ego's predicted path at
 * that sample (and, for a lane change, every object in the target lane).
 * These are the control points "adapting to the lead vehicle, stop line,
 * crosswalk or obstacle".
 *
 * Path. A cubic Bezier in the ego frame with equally spaced x control
 * points P0 = (0, y0), P1 = (D/3, .), P2 = (2D/3, .), P3 = (D, y_target), so
 * x(u) = D u and y at distance s is the Bezier's y(u) at u = s / D: the
 * smoothstep blend beta(u) = 3u^2 - 2u^3 from the current lane centre (plus
 * the ego's present offset from it, which decays) to the target lane centre:
 *   y(s) = yc0(s) + (1 - beta) off0 + beta (yct(s) - yc0(s)),   D = distance in lc_duration_s
 * (keep-lane maneuvers use the same curve with yct = yc0: the offset decays).
 * When the ego already moves toward the target (centring, or a lane change
 * under way that the vehicle executes faster than planned), D is shortened to
 * 3 |dy| / |m0| (not below 40 %), where the cubic stops overshooting.
 * Lateral acceleration a_lat = v^2 |y''(s)| (small-slope curvature), which is
 * 6 dy / T^2 at the ends of a straight-road change plus v^2 times the lane
 * curvature. A lane change whose slope 1.5 dy / D across the lanes (dy the
 * target centre's offset at D from the origin lane's, less the ego's present
 * offset) exceeds CORMP_LC_SLOPE_MAX
 * is rejected DYNAMICS (a car cannot move sideways at walking pace).
 *
 * Feasibility, in the order of cormp_reject_t; the first rule that fails is
 * recorded and the rest are skipped. See the rule functions below.
 */
#include <math.h>
#include <string.h>

#include "internal.h"

static int is_lateral(int m)
{
    return m == CORMP_M_CLL || m == CORMP_M_CLR;
}

static int crossing_forbidden(uint8_t mark)
{
    return mark == CORMP_MARK_SOLID || mark == CORMP_MARK_DOUBLE || mark == CORMP_MARK_ROAD_EDGE;
}

double cormp_rss_distance(const cormp_params_t *p, double v_rear, double v_front)
{
    double rho = p->rss_response_s;
    double vr = v_rear + rho * p->rss_accel_max_mps2;
    double d = v_rear * rho + 0.5 * p->rss_accel_max_mps2 * rho * rho + vr * vr / (2.0 * p->rss_brake_min_mps2) -
               v_front * v_front / (2.0 * p->rss_brake_max_mps2);
    return d > 0.0 ? d : 0.0;
}

static double follow_accel(const cormp_params_t *p, double v, double gap, double vl)
{
    double d_des = p->time_gap_s * v + p->standstill_gap_m;
    double a = CORMP_FOLLOW_KV * (vl - v) + CORMP_FOLLOW_KG * (gap - d_des);
    if (v > vl && gap > d_des) {
        double b = (v - vl) * (v - vl) / (2.0 * (gap - d_des));
        a = cormp_min(a, -b);
    }
    return a;
}

#define PATH_TAB CORMP_PATH_TAB /* samples of the path table used for meeting points */

typedef struct {
    const cormp_lane_t *l0, *lt;
    double off0, D;
    double m0; /* slope of the ego's heading relative to its lane, tan(heading_rad) */
    double s_max, inv_ds;
    double tab[PATH_TAB + 1]; /* y at s = j * s_max / PATH_TAB */
    int curved;               /* the tabulated y varies by more than 5 cm */
    double lo, hi;            /* the smallest and largest tabulated y */
    double range;             /* max |y(s) - y(0)| over the table */
    double lead_hx_max;       /* largest half length among the lead candidates */
    uint8_t (*memo)[CORMP_MAX_SAMPLES]; /* the keep-lane estimate's lateral test results, or NULL */
    const double *sx0, *sd;   /* lead_bounds() of the candidates */
    const double *hy_need;    /* lead_margins() of the candidates */
    const double *u;          /* u_k = k / (n - 1) as in the prediction (the scene's) */
    double hx_e;              /* the ego's half length */
    double hw_e;              /* the ego's half width */
    double inflate_lon, inflate_lat; /* inflate_lon_m, inflate_lat_m */
} path_t;

static double beta(double u)
{
    return u * u * (3.0 - 2.0 * u);
}

/* Lateral position of the path at s: the smoothstep blend plus the Hermite
 * term m0 D u (1 - u)^2 that starts the path along the ego's present heading
 * (so a change in progress continues smoothly when it is planned again). */
static double path_y(const path_t *pa, double s)
{
    double u = cormp_clamp(s / pa->D, 0.0, 1.0);
    double b = beta(u);
    double y0 = cormp_lane_y(pa->l0, s);
    double dl = pa->lt == pa->l0 ? 0.0 : cormp_lane_y(pa->lt, s) - y0; /* y - y is exactly 0 */
    return y0 + (1.0 - b) * pa->off0 + b * dl + pa->m0 * pa->D * u * (1.0 - u) * (1.0 - u);
}

static double path_ddy(const path_t *pa, double s)
{
    double D = pa->D;
    double u = cormp_clamp(s / D, 0.0, 1.0);
    double b = beta(u);
    double bdd = (u < 1.0) ? (6.0 - 12.0 * u) / (D * D) : 0.0;
    double hdd = (u < 1.0) ? pa->m0 * (6.0 * u - 4.0) / D : 0.0;
    double dlt = cormp_lane_y(pa->lt, s) - cormp_lane_y(pa->l0, s);
    return (1.0 - b) * cormp_lane_ddy(pa->l0, s) + b * cormp_lane_ddy(pa->lt, s) + (dlt - pa->off0) * bdd + hdd;
}

/* cormp_clamp(x, lo, hi) for lo <= hi: lo > x ? lo : x, then hi < that ? hi
 * : that (the same tests, the same result, NaN included). */
static inline v2_t v2_clamp(v2_t x, v2_t lo, v2_t hi)
{
    return v2_min(hi, v2_max(lo, x));
}

/* cormp_lane_y() at two points (a lane's span has x_start < x_end). */
static inline v2_t v2_lane_y(const cormp_lane_t *l, v2_t x)
{
    v2_t t = v2_clamp(x, v2_splat(l->x_start_m), v2_splat(l->x_end_m));
    return v2_add(v2_splat(l->c[0]),
                  v2_mul(t, v2_add(v2_splat(l->c[1]), v2_mul(t, v2_add(v2_splat(l->c[2]),
                                                                         v2_mul(t, v2_splat(l->c[3])))))));
}

/* Tabulate the path up to s_max (linear interpolation between samples, y
 * held beyond): meeting points are looked up for every object at every
 * sample, where evaluating the lane polynomials each time would dominate. */
static void path_table(path_t *pa, double s_max)
{
    int j;
    pa->s_max = cormp_max(s_max, 1.0);
    pa->inv_ds = (double)PATH_TAB / pa->s_max;
    double lo, hi;
    {
        /* path_y() at the points j * s_max / PATH_TAB, two at a time, each
         * with path_y()'s operations in its order:
         *   u = clamp(s / D, 0, 1) (s >= D gives s / D >= 1, so 1),
         *   b = u u (3 - 2 u), y0 = lane_y(l0, s), dl = lane_y(lt, s) - y0
         *   (0 on a keep-lane path),
         *   y = y0 + (1 - b) off0 + b dl + m0 D u (1 - u) (1 - u) */
        const cormp_lane_t *l0 = pa->l0, *lt = pa->lt;
        const int keep = lt == l0;
        const v2_t zero = v2_splat(0.0), one = v2_splat(1.0), two = v2_splat(2.0), three = v2_splat(3.0);
        const v2_t sm = v2_splat(pa->s_max), ntab = v2_splat((double)PATH_TAB), vD = v2_splat(pa->D);
        const v2_t off0 = v2_splat(pa->off0), m0 = v2_splat(pa->m0);
        double ys[PATH_TAB + 2]; /* the last pair's second point is past the table */
        for (j = 0; j <= PATH_TAB; j += 2) {
            v2_t sj = v2_div(v2_mul(v2_pair((double)j, (double)(j + 1)), sm), ntab);
            v2_t u = v2_clamp(v2_div(sj, vD), zero, one);
            v2_t b = v2_mul(v2_mul(u, u), v2_sub(three, v2_mul(two, u)));
            v2_t y0 = v2_lane_y(l0, sj);
            v2_t dl = keep ? zero : v2_sub(v2_lane_y(lt, sj), y0);
            v2_t herm = v2_mul(v2_mul(v2_mul(v2_mul(m0, vD), u), v2_sub(one, u)), v2_sub(one, u));
            v2_store(&ys[j], v2_add(v2_add(v2_add(y0, v2_mul(v2_sub(one, b), off0)), v2_mul(b, dl)), herm));
        }
        memcpy(pa->tab, ys, sizeof pa->tab);
    }
    {
        /* in four interleaved chains (independent, so they go in parallel:
         * one chain of 32 dependent min/max was a wait on every step); every
         * use of the bounds adds or subtracts another value, compares, or
         * takes their difference, so which of -0 and +0 a bound of 0 comes
         * out as makes no difference */
        double l4[4], h4[4];
        l4[0] = l4[1] = l4[2] = l4[3] = h4[0] = h4[1] = h4[2] = h4[3] = pa->tab[0];
        for (j = 1; j + 3 <= PATH_TAB; j += 4) {
            l4[0] = cormp_min(l4[0], pa->tab[j]);
            h4[0] = cormp_max(h4[0], pa->tab[j]);
            l4[1] = cormp_min(l4[1], pa->tab[j + 1]);
            h4[1] = cormp_max(h4[1], pa->tab[j + 1]);
            l4[2] = cormp_min(l4[2], pa->tab[j + 2]);
            h4[2] = cormp_max(h4[2], pa->tab[j + 2]);
            l4[3] = cormp_min(l4[3], pa->tab[j + 3]);
            h4[3] = cormp_max(h4[3], pa->tab[j + 3]);
        }
        for (; j <= PATH_TAB; j++) {
            l4[0] = cormp_min(l4[0], pa->tab[j]);
            h4[0] = cormp_max(h4[0], pa->tab[j]);
        }
        lo = cormp_min(cormp_min(l4[0], l4[1]), cormp_min(l4[2], l4[3]));
        hi = cormp_max(cormp_max(h4[0], h4[1]), cormp_max(h4[2], h4[3]));
    }
    pa->lo = lo;
    pa->hi = hi;
    pa->curved = hi - lo > 0.05;
    pa->range = cormp_max(hi - pa->tab[0], pa->tab[0] - lo);
}

static double path_y_fast(const path_t *pa, double s)
{
    double f = s * pa->inv_ds;
    int j;
    if (f <= 0.0) {
        return pa->tab[0];
    }
    if (f >= (double)PATH_TAB) {
        return pa->tab[PATH_TAB];
    }
    j = (int)f;
    f -= (double)j;
    return pa->tab[j] + f * (pa->tab[j + 1] - pa->tab[j]);
}

/* Objects that may lead the ego on this maneuver: ahead at some sample and
 * laterally within reach of the path. */
static int lead_candidates(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc,
                           const cormp_traj_t *tr, int n, uint8_t idx[CORMP_MAX_OBJECTS], double *hx_max)
{
    int i, k, c = 0;
    *hx_max = 0.0;
    double ylo = tr->y[0], yhi = tr->y[0];
    double hy_e = 0.5 * w->ego.width_m + p->inflate_lat_m;
    for (k = 1; k < n; k++) {
        ylo = cormp_min(ylo, tr->y[k]);
        yhi = cormp_max(yhi, tr->y[k]);
    }
    for (i = 0; i < (int)sc->n_pred; i++) {
        const cormp_pred_t *pr = &sc->pred[i];
        if (pr->follower || pr->xmax <= 0.0) {
            continue;
        }
        if (pr->ymax + pr->hy < ylo - hy_e || pr->ymin - pr->hy > yhi + hy_e) {
            if (!(pr->lane == tr->target_lane || pr->lane_end == tr->target_lane)) {
                continue;
            }
        }
        idx[c++] = (uint8_t)i;
        *hx_max = cormp_max(*hx_max, pr->hx);
    }
    /* sorted by the smallest x each reaches over the horizon, so that the
     * nearest-lead search can stop early (insertion sort, at most 64) */
    for (i = 1; i < c; i++) {
        uint8_t v = idx[i];
        int j = i - 1;
        while (j >= 0 && sc->pred[idx[j]].xmin > sc->pred[v].xmin) {
            idx[j + 1] = idx[j];
            j--;
        }
        idx[j + 1] = v;
    }
    return c;
}

/* Lower bounds on the x of the candidates from position c on at any
 * sample: a prediction's x at sample k is x0 + D u_k (recognition.c), so it
 * is at least sx0[c] + u_k sd[c] with sx0 and sd the smallest x0 and D
 * from c on (rounding keeps the order: u_k >= 0, the same u_k and the same
 * operations). */
static void lead_bounds(const cormp_params_t *p, const cormp_scene_t *sc, const uint8_t *idx, int nc, int n,
                        double *sx0, double *sd)
{
    int c;
    double T = (double)(n - 1) * p->dt_s; /* as in the prediction */
    for (c = nc - 1; c >= 0; c--) {
        const cormp_pred_t *pr = &sc->pred[idx[c]];
        double x0 = pr->x[0], D = pr->vx * T;
        sx0[c] = c == nc - 1 ? x0 : cormp_min(x0, sx0[c + 1]);
        sd[c] = c == nc - 1 ? D : cormp_min(D, sd[c + 1]);
    }
}

/* Index of the path table's segment that holds s: floor(s * inv_ds)
 * within 0 .. PATH_TAB - 1 (truncation is floor for the positive values
 * that reach it; no call into libm). */
static int path_segment(const path_t *pa, double s)
{
    double f = s * pa->inv_ds;
    if (f <= 0.0) {
        return 0;
    }
    if (f >= (double)(PATH_TAB - 1)) {
        return PATH_TAB - 1;
    }
    return (int)f;
}

/* Unit tangent (tx[j], ty[j]) of each of the path table's segments. */
static void path_tangents(const path_t *pa, double tx[PATH_TAB], double ty[PATH_TAB])
{
    int j;
    for (j = 0; j < PATH_TAB; j++) { /* independent segments: vectorised */
        double sl = (pa->tab[j + 1] - pa->tab[j]) * pa->inv_ds;
        tx[j] = 1.0 / sqrt(1.0 + sl * sl);
        ty[j] = sl * tx[j];
    }
}

/* Lateral clearance at sample k across the ego's direction of travel there
 * (the path's tangent), between the ego's footprint (aligned with it) and
 * the object's, both projected on the path's normal; the object's with
 * lon_m added to its length, and at its own heading or its predicted
 * direction of motion, whichever projects wider. The boxes in ego axes
 * measure the clearance along the ego frame's y: while the ego's heading is
 * off its lane (a lane change under way) the lanes slope in that frame, and
 * two cars parallel in adjacent lanes, one a few metres behind the other,
 * overlap in y although they are a lane apart. Both footprints lie within
 * their projections on any axis, so a clearance on this axis is one the
 * footprints have. (tx, ty): the tangent of the path table's segment that
 * holds the ego's s at sample k, the same for every object (the caller
 * computes the segments' tangents once). Returns the larger of this
 * clearance and latc_ax, the clearance along the ego frame's y; or, when
 * that is below `below` (a caller that only needs to know that: -1e300
 * for the exact value), a value below `below`. */
static double normal_clearance(const cormp_pred_t *pr, const cormp_traj_t *tr, int n, int k, double tx, double ty,
                               double hw_e, double lon_m, double latc_ax, double below)
{
    double dn = fabs((pr->y[k] - tr->y[k]) * tx - (pr->x[k] - tr->s[k]) * ty);
    double hl = pr->hl + lon_m;
    double ext = hl * fabs(pr->sin_h * tx - pr->cos_h * ty) + pr->hw * fabs(pr->cos_h * tx + pr->sin_h * ty);
    int k0 = k < n - 1 ? k : k - 1;
    if (dn - ext - hw_e <= latc_ax) {
        /* the direction of motion can only widen ext: no larger than latc_ax
         * either way, and the result is max(latc_ax, clearance) */
        return latc_ax;
    }
    if (dn - ext - hw_e < below) {
        /* the result is at most this: below `below` whatever the direction
         * of motion adds, which is all the caller asks then */
        return dn - ext - hw_e;
    }
    if (k0 >= 0) {
        double mx = pr->x[k0 + 1] - pr->x[k0], my = pr->y[k0 + 1] - pr->y[k0];
        double ml = sqrt(mx * mx + my * my);
        if (ml > 1e-3) {
            double c = mx / ml, sn = my / ml;
            ext = cormp_max(ext, hl * fabs(sn * tx - c * ty) + pr->hw * fabs(c * tx + sn * ty));
        }
    }
    return cormp_max(latc_ax, dn - ext - hw_e);
}

/* The lateral term of the safety resource for a clearance c (less the
 * uncertainty), clamp(c / safe_lat, 0, 1) with safe_lat > 0: c >= safe_lat
 * gives c / safe_lat >= 1 and c < 0 a quotient below 0, the clamp's 1 and 0
 * without the division (side by side in one lane c is negative). */
static inline double mu_lat_of(double c, double safe_lat)
{
    if (c >= safe_lat) {
        return 1.0;
    }
    if (c < 0.0) {
        return 0.0;
    }
    return cormp_clamp(c / safe_lat, 0.0, 1.0);
}

/* Side by side with the ego now (longitudinally within the collision
 * margin) and laterally clear: half of the present clearance, the collision
 * margin for this object (no maneuver can change the present; one that
 * halves the clearance collides); else no cap (1e30). y0: the ego's y now,
 * hy_e: its half width as the caller counts it. */
static double side_by_side_margin(const cormp_pred_t *pr, double y0, double hx_e, double hy_e, double inflate_lon)
{
    double latc0 = fabs(pr->y[0] - y0) - pr->hy - hy_e;
    if (latc0 > 0.0 && fabs(pr->x[0]) - pr->hx - hx_e < inflate_lon + pr->unc0_m) {
        return 0.5 * latc0;
    }
    return 1e30;
}

/* For each lead candidate (idx order) the lateral clearance it must leave
 * the path to be out of the way: the ego's half width plus inflate_lat_m,
 * or plus the collision margin when that is smaller (side by side now,
 * side_by_side_margin()); the same at every sample, so made once per path. */
static void lead_margins(const path_t *pa, const cormp_scene_t *sc, const uint8_t *idx, int nc, double *hy_need)
{
    int c;
    for (c = 0; c < nc; c++) {
        const cormp_pred_t *pr = &sc->pred[idx[c]];
        hy_need[c] = pa->hw_e + cormp_min(pa->inflate_lat,
                                          side_by_side_margin(pr, pa->tab[0], pa->hx_e, pa->hw_e, pa->inflate_lon));
    }
}

/* Nearest lead at sample k: the nearest object ahead that is in the way
 * where the ego's path meets it (the path's y where the ego's front reaches
 * the object's rear), or any object in a lane change's target lane. Returns 1
 * and fills gap and speed. */
static inline int lead_at(const cormp_scene_t *sc,
                          const cormp_traj_t *tr, const path_t *path, int lateral, const uint8_t *idx, int nc, int k,
                          double s, double *gap, double *vl)
{
    int c, found = 0;
    const double hx_e = path->hx_e, u = path->u[k];
    for (c = 0; c < nc; c++) {
        const cormp_pred_t *pr = &sc->pred[idx[c]];
        double dx = pr->x[k] - s;
        double g;
        if (found && cormp_max(pr->xmin, path->sx0[c] + path->sd[c] * u) - s - path->lead_hx_max - hx_e > *gap) {
            break; /* every later candidate is at least this far at this sample */
        }
        if (dx <= 0.0) {
            continue;
        }
        g = dx - pr->hx - hx_e;
        if (found && g >= *gap) {
            continue; /* not nearer than the lead found: its lateral test cannot change the result */
        }
        if (!(lateral && (pr->lane == tr->target_lane || pr->lane_end == tr->target_lane))) {
            /* Where the ego's front meets the object's rear (s + g) the test
             * does not depend on s: on the shared keep-lane path it is
             * computed once per candidate and sample. Alongside (g < 0) the
             * meeting point is the ego's own s. */
            uint8_t *memo = (path->memo != NULL && g >= 0.0) ? &path->memo[c][k] : NULL;
            if (memo != NULL && *memo != 0) {
                if (*memo == 2) {
                    continue;
                }
            } else {
                /* Side by side now and laterally clear by less than the margin:
                 * the same margin as the collision rule's (half of the present
                 * clearance), or an object the collision rule lets the ego pass
                 * (a car stopped across the ego's path just short of it) would
                 * still be a lead at a negative gap and hold the ego at
                 * standstill (lead_margins(), per candidate). */
                double hy_need = path->hy_need[c];
                double y_meet, off = fabs(pr->y[k] - path->tab[0]) - pr->hy - hy_need;
                int clear = off >= path->range; /* clear of anything the path can reach */
                if (!clear) {
                    y_meet = path->curved ? path_y_fast(path, g >= 0.0 ? pr->x[k] - pr->hx - hx_e : s)
                                          : path->tab[0];
                    clear = fabs(pr->y[k] - y_meet) >= pr->hy + hy_need;
                }
                if (memo != NULL) {
                    *memo = (uint8_t)(clear ? 2 : 1);
                }
                if (clear) {
                    continue;
                }
            }
        }
        if (!found || g < *gap) {
            *gap = g;
            *vl = cormp_max(0.0, pr->vx);
            found = 1;
        }
    }
    return found;
}

typedef struct {
    int m;
    double cap;       /* speed cap of the profile */
    double b_stop;    /* STOP deceleration (positive) */
    int kld_follow;   /* KLD has a slower lead */
    double kld_vl;
    int target_free;  /* lane change target has no lead */
} prof_t;

/* A trajectory being built, from build_begin() to build_end(): the
 * profile's settings, the first path estimate and the lead candidates on
 * it. */
typedef struct {
    prof_t pf;
    path_t path;
    int nc;
    uint8_t idx[CORMP_MAX_OBJECTS];
    double sx0[CORMP_MAX_OBJECTS], sd[CORMP_MAX_OBJECTS];
    double hy_need[CORMP_MAX_OBJECTS];
} build_t;

/* One profile being integrated: its constants in the struct (the stores
 * into tr could alias the parameters for the compiler, which would reload
 * them at every sample) and its state from sample to sample. */
typedef struct {
    cormp_traj_t *tr;
    const path_t *path;
    const uint8_t *idx;
    int nc, m, kld_follow, target_free, lateral, same;
    double dt, acc, dec, a_min, a_max, j_lo, j_hi, cap, kld_vl, b_stop;
    double s, v, a_prev, amax_abs;
} integ_t;

static void integ_init(integ_t *it, const cormp_params_t *p, const cormp_world_t *w, cormp_traj_t *tr,
                       const build_t *b)
{
    const prof_t *pf = &b->pf;
    it->tr = tr;
    it->path = &b->path;
    it->idx = b->idx;
    it->nc = b->nc;
    it->m = pf->m;
    it->kld_follow = pf->kld_follow;
    it->target_free = pf->target_free;
    it->lateral = is_lateral(pf->m);
    it->same = pf->m == CORMP_M_KLA;
    it->dt = p->dt_s;
    it->acc = p->accel_mps2;
    it->dec = p->decel_mps2;
    it->a_min = p->a_min_mps2;
    it->a_max = p->a_max_mps2;
    it->j_lo = p->jerk_min_mps3 * p->dt_s;
    it->j_hi = p->jerk_max_mps3 * p->dt_s;
    it->cap = pf->cap;
    it->kld_vl = pf->kld_vl;
    it->b_stop = pf->b_stop;
    it->s = 0.0;
    it->v = w->ego.speed_mps;
    it->a_prev = cormp_clamp(w->ego.accel_mps2, p->a_min_mps2, p->a_max_mps2);
    it->amax_abs = 0.0;
}

/* Sample k of the profile (k < n - 1): its target acceleration, the lead's
 * law, the jerk and acceleration bounds, and the step to sample k + 1. */
CORMP_ALWAYS_INLINE void integ_step(const cormp_params_t *p, const cormp_scene_t *sc, integ_t *it, int k)
{
    cormp_traj_t *tr = it->tr;
    const double dt = it->dt, v = it->v, a_prev = it->a_prev;
    double at, a, gap = 0.0, vl = 0.0;
    int lead;
    tr->s[k] = it->s;
    tr->v[k] = v;
    lead = lead_at(sc, tr, it->path, it->lateral, it->idx, it->nc, k, it->s, &gap, &vl);
    switch (it->m) {
    case CORMP_M_KLA:
        at = cormp_max(cormp_min(it->acc, CORMP_SPEED_GAIN * (it->cap - v)), -it->dec);
        break;
    case CORMP_M_KLS:
        at = 0.0;
        break;
    case CORMP_M_KLD:
        if (it->kld_follow) {
            if (v > it->kld_vl && lead) {
                double dd = gap - (p->time_gap_s * v + p->standstill_gap_m);
                double b = dd > 0.05 ? (v - vl) * (v - vl) / (2.0 * dd) : -it->a_min;
                at = -cormp_clamp(b, it->dec, -it->a_min);
            } else {
                at = 0.0;
            }
        } else {
            at = -it->dec;
        }
        break;
    case CORMP_M_STOP:
        at = -it->b_stop;
        break;
    default: /* lane changes */
        at = it->target_free ? cormp_min(it->acc, CORMP_SPEED_GAIN * (it->cap - v))
                             : cormp_min(0.0, CORMP_SPEED_GAIN * (it->cap - v));
        at = cormp_max(at, -it->dec);
        break;
    }
    if (lead) {
        double fa = follow_accel(p, v, gap, vl);
        /* KLS (target 0) takes the same acceleration when KLA's target is 0
         * or the lead's law is below both: min() returns that operand */
        it->same = it->same && (at == 0.0 || fa <= cormp_min(at, 0.0));
        at = cormp_min(at, fa);
    } else {
        it->same = it->same && at == 0.0;
    }
    at = cormp_clamp(at, it->a_min, it->a_max);
    if (v <= 0.0 && at <= 0.0) {
        a = 0.0; /* holding at standstill */
    } else {
        a = a_prev + cormp_clamp(at - a_prev, it->j_lo, it->j_hi);
    }
    if (v + a * dt < 0.0) {
        double ts = -v / a;
        it->s += 0.5 * v * ts;
        it->v = 0.0;
    } else {
        it->s += v * dt + 0.5 * a * dt * dt;
        it->v = v + a * dt;
    }
    tr->a[k] = a;
    it->amax_abs = cormp_max(it->amax_abs, fabs(a));
    it->a_prev = (it->v <= 0.0 && a < 0.0) ? 0.0 : a;
}

/* The last sample, the peak and KLS's flag; returns the stopping position
 * of the centre (s at standstill, or s_N + v_N^2 / 2b for STOP). */
static double integ_finish(integ_t *it, int n, int *kls_same)
{
    cormp_traj_t *tr = it->tr;
    tr->s[n - 1] = it->s;
    tr->v[n - 1] = it->v;
    tr->a[n - 1] = it->a_prev;
    tr->a_lon_peak_mps2 = it->amax_abs;
    if (kls_same != NULL) {
        *kls_same = it->same;
    }
    if (it->m == CORMP_M_STOP && tr->v[n - 1] > 0.0 && it->b_stop > 0.0) {
        return tr->s[n - 1] + tr->v[n - 1] * tr->v[n - 1] / (2.0 * it->b_stop);
    }
    return tr->s[n - 1];
}

/* Integrate the profile of one maneuver; returns the stopping position of
 * the centre (s at standstill, or s_N + v_N^2 / 2b for STOP). */
static double integrate(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc, cormp_traj_t *tr,
                        const build_t *b, int *kls_same)
{
    const int n = (int)sc->n_samples;
    integ_t it;
    int k;
    integ_init(&it, p, w, tr, b);
    for (k = 0; k < n - 1; k++) {
        integ_step(p, sc, &it, k);
    }
    return integ_finish(&it, n, kls_same);
}

/* Two profiles integrated side by side, sample by sample: each is the
 * same arithmetic as integrate()'s, but the two chains of dependent
 * operations (a sample's step needs the one before) are independent of
 * each other, so the processor runs them in parallel. */
static void integrate2(const cormp_params_t *p, const cormp_scene_t *sc, int n, integ_t *ia, integ_t *ib)
{
    int k;
    for (k = 0; k < n - 1; k++) {
        integ_step(p, sc, ia, k);
        integ_step(p, sc, ib, k);
    }
    (void)integ_finish(ia, n, NULL);
    (void)integ_finish(ib, n, NULL);
}

/* Three profiles side by side (KLA, KLD and STOP's first integration);
 * returns the third's stopping position. */
static double integrate3(const cormp_params_t *p, const cormp_scene_t *sc, int n, integ_t *ia, integ_t *ib,
                         integ_t *ic, int *kls_same_a)
{
    int k;
    for (k = 0; k < n - 1; k++) {
        integ_step(p, sc, ia, k);
        integ_step(p, sc, ib, k);
        integ_step(p, sc, ic, k);
    }
    (void)integ_finish(ia, n, kls_same_a);
    (void)integ_finish(ib, n, NULL);
    return integ_finish(ic, n, NULL);
}

/* Nearest stop point for the front bumper (ego frame x), CORMP_FAR if none. */
static double stop_point(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc)
{
    const cormp_lane_t *l0 = &w->lane[sc->ego_lane];
    double hx_e = 0.5 * w->ego.length_m, best = CORMP_FAR;
    int i;
    for (i = 0; i < (int)w->n_light; i++) {
        const cormp_light_t *lt = &w->light[i];
        if (lt->lane_id == l0->id && lt->state != CORMP_LIGHT_GREEN && lt->stop_line_x_m >= hx_e) {
            best = cormp_min(best, lt->stop_line_x_m - p->inflate_lon_m);
        }
    }
    for (i = 0; i < (int)w->n_crosswalk; i++) {
        const cormp_crosswalk_t *c = &w->crosswalk[i];
        double yc = cormp_lane_y(l0, c->x_near_m);
        if (sc->cw_occupied[i] && c->x_near_m >= hx_e && c->y_right_m <= yc + 0.5 * l0->width_m &&
            c->y_left_m >= yc - 0.5 * l0->width_m) {
            best = cormp_min(best, c->x_near_m - p->inflate_lon_m);
        }
    }
    for (i = 0; i < (int)sc->n_pred; i++) {
        const cormp_pred_t *pr = &sc->pred[i];
        double y0 = pr->y[0];
        if (!pr->stopped || pr->x[0] <= 0.0 || pr->follower) {
            continue;
        }
        if (pr->lane == sc->ego_lane || fabs(y0 - cormp_lane_y(l0, pr->x[0])) < pr->hy + 0.5 * w->ego.width_m) {
            best = cormp_min(best, pr->x[0] - pr->hx - p->standstill_gap_m);
        }
    }
    if (cormp_lane_really_ends(w, sc->ego_lane)) {
        best = cormp_min(best, l0->x_end_m - p->inflate_lon_m);
    }
    return best;
}

/* The lanes that can contain a sample of the trajectory: a lane whose
 * centre over the samples' x span (within c0 +- |c1| X + |c2| X^2 + |c3| X^3,
 * X the largest |x| it is evaluated at) stays farther than half its width
 * (plus 1e-6 m for rounding) from every sample's y contains none. */
static void lanes_within(const cormp_world_t *w, const cormp_traj_t *tr, int n, uint8_t cand[CORMP_MAX_LANES])
{
    int i, k;
    double ylo = tr->y[0], yhi = tr->y[0], slo = tr->s[0], shi = tr->s[0];
    for (k = 1; k < n; k++) {
        ylo = cormp_min(ylo, tr->y[k]);
        yhi = cormp_max(yhi, tr->y[k]);
        slo = cormp_min(slo, tr->s[k]);
        shi = cormp_max(shi, tr->s[k]);
    }
    for (i = 0; i < (int)w->n_lane; i++) {
        const cormp_lane_t *l = &w->lane[i];
        double X = cormp_max(fabs(cormp_clamp(slo, l->x_start_m, l->x_end_m)),
                             fabs(cormp_clamp(shi, l->x_start_m, l->x_end_m)));
        double dev = X * (fabs(l->c[1]) + X * (fabs(l->c[2]) + X * fabs(l->c[3])));
        double gap = cormp_max(l->c[0] - dev - yhi, ylo - (l->c[0] + dev));
        cand[i] = (uint8_t)!(gap > 0.5 * l->width_m + 1e-6);
    }
}

/* cormp_lane_at() over the lanes marked in cand (the others cannot win). */
static int lane_at_in(const cormp_world_t *w, const uint8_t cand[CORMP_MAX_LANES], double x, double y)
{
    int i, best = -1;
    double best_d = 1e30;
    for (i = 0; i < (int)w->n_lane; i++) {
        const cormp_lane_t *l = &w->lane[i];
        double d;
        if (!cand[i] || x > l->x_end_m) {
            continue;
        }
        d = fabs(y - cormp_lane_y(l, x));
        if (d <= 0.5 * l->width_m && d < best_d) {
            best_d = d;
            best = i;
        }
    }
    return best;
}

/* The first path estimate, its lead candidates and the profile's settings. */
static void build_begin(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m, int target_lane,
                        double t_lat_s, build_t *b)
{
    cormp_traj_t *tr = &sc->traj[m];
    int n = (int)sc->n_samples, k;
    double v0 = w->ego.speed_mps, T = (double)(n - 1) * p->dt_s;
    const cormp_lane_t *l0 = &w->lane[sc->ego_lane];
    const cormp_lane_t *lt = &w->lane[target_lane];
    double hx_e = 0.5 * w->ego.length_m;

    memset(&b->pf, 0, sizeof b->pf);
    memset(&b->path, 0, sizeof b->path);
    tr->target_lane = (int8_t)target_lane;
    tr->dyn_fail = 0;
    b->pf.m = m;
    b->pf.cap = cormp_min(l0->speed_limit_mps, lt->speed_limit_mps);

    /* First path estimate from the present speed, to find the leads. */
    b->path.l0 = l0;
    b->path.lt = lt;
    b->path.off0 = -cormp_lane_y(l0, 0.0);
    b->path.m0 = sc->m0;
    b->path.D = cormp_max(1.0, v0 * t_lat_s);
    b->path.u = sc->u;
    b->path.hx_e = hx_e;
    b->path.hw_e = 0.5 * w->ego.width_m;
    b->path.inflate_lon = p->inflate_lon_m;
    b->path.inflate_lat = p->inflate_lat_m;
    for (k = 0; k < n; k++) {
        tr->s[k] = v0 * (double)k * p->dt_s;
    }
    if (target_lane == sc->ego_lane && sc->est_valid && sc->est_d == b->path.D) {
        /* the keep-lane estimate does not depend on the maneuver */
        b->path.s_max = sc->est_smax;
        b->path.inv_ds = (double)PATH_TAB / b->path.s_max;
        memcpy(b->path.tab, sc->est_tab, sizeof b->path.tab);
        b->path.curved = sc->est_curved;
        b->path.range = sc->est_range;
        b->path.lo = sc->est_lo;
        b->path.hi = sc->est_hi;
        memcpy(tr->y, sc->est_y, (size_t)n * sizeof tr->y[0]);
        b->nc = sc->est_nc;
        memcpy(b->idx, sc->est_idx, (size_t)b->nc);
        b->path.lead_hx_max = sc->est_hx_max;
        b->path.memo = sc->est_lead_memo;
        b->path.sx0 = sc->est_sx0;
        b->path.sd = sc->est_sd;
        b->path.hy_need = sc->est_hy_need;
    } else {
        path_table(&b->path, cormp_max(b->path.D, tr->s[n - 1] + p->crowd_ahead_m + 60.0));
        for (k = 0; k < n; k++) {
            tr->y[k] = path_y_fast(&b->path, tr->s[k]); /* estimate: the table is close enough */
        }
        b->nc = lead_candidates(p, w, sc, tr, n, b->idx, &b->path.lead_hx_max);
        lead_bounds(p, sc, b->idx, b->nc, n, b->sx0, b->sd);
        lead_margins(&b->path, sc, b->idx, b->nc, b->hy_need);
        b->path.sx0 = b->sx0;
        b->path.sd = b->sd;
        b->path.hy_need = b->hy_need;
        if (target_lane == sc->ego_lane) {
            sc->est_d = b->path.D;
            sc->est_smax = b->path.s_max;
            memcpy(sc->est_tab, b->path.tab, sizeof b->path.tab);
            sc->est_curved = (uint8_t)b->path.curved;
            sc->est_range = b->path.range;
            sc->est_lo = b->path.lo;
            sc->est_hi = b->path.hi;
            memcpy(sc->est_y, tr->y, (size_t)n * sizeof tr->y[0]);
            sc->est_nc = (uint8_t)b->nc;
            memcpy(sc->est_idx, b->idx, (size_t)b->nc);
            sc->est_hx_max = b->path.lead_hx_max;
            memset(sc->est_lead_memo, 0, (size_t)b->nc * sizeof sc->est_lead_memo[0]);
            b->path.memo = sc->est_lead_memo;
            memcpy(sc->est_sx0, b->sx0, (size_t)b->nc * sizeof b->sx0[0]);
            memcpy(sc->est_hy_need, b->hy_need, (size_t)b->nc * sizeof b->hy_need[0]);
            memcpy(sc->est_sd, b->sd, (size_t)b->nc * sizeof b->sd[0]);
            sc->est_valid = 1;
        }
    }

    if (m == CORMP_M_KLD) {
        double gap = 0.0, vl = 0.0;
        if (lead_at(sc, tr, &b->path, 0, b->idx, b->nc, 0, 0.0, &gap, &vl) && vl < v0) {
            b->pf.kld_follow = 1;
            b->pf.kld_vl = vl;
        }
    }
    if (is_lateral(m)) {
        int c;
        b->pf.target_free = 1;
        for (c = 0; c < b->nc; c++) {
            const cormp_pred_t *pr = &sc->pred[b->idx[c]];
            /* "free" = no slower lead within reach: behind a faster one the
             * change may still speed up, the lead-following law caps it */
            if ((pr->lane == target_lane || pr->lane_end == target_lane) && pr->x[0] > 0.0 &&
                pr->x[0] < v0 * T + p->crowd_ahead_m && pr->vx <= v0) {
                b->pf.target_free = 0;
            }
        }
    }
}

/* STOP's deceleration before its first integration: stop_decel_mps2
 * without a stop point (returns 0), else the first guess for stopping
 * within d (returned in *d_out, the distance of the stop point from the
 * ego's front). */
static int stop_begin(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc, build_t *b,
                      double *d_out)
{
    double v0 = w->ego.speed_mps;
    double hx_e = 0.5 * w->ego.length_m;
    double xs = stop_point(p, w, sc);
    double d, a0;
    int it;
    if (xs >= CORMP_FAR) {
        b->pf.b_stop = p->stop_decel_mps2;
        return 0;
    }
    d = xs - hx_e;
    a0 = cormp_clamp(w->ego.accel_mps2, p->a_min_mps2, p->a_max_mps2);
    b->pf.b_stop = d > 0.05 ? v0 * v0 / (2.0 * d) : -p->a_min_mps2;
    /* first guess with the jerk-limited ramp: reaching -b from a0 takes
     * t_r = (a0 + b) / |jerk_min|, about v t_r / 2 of extra distance */
    for (it = 0; it < 2 && d > 0.05; it++) {
        double tr_s = cormp_max(0.0, a0 + b->pf.b_stop) / -p->jerk_min_mps3;
        double d_eff = cormp_max(d - 0.5 * v0 * tr_s, 0.25 * d);
        b->pf.b_stop = v0 * v0 / (2.0 * d_eff);
    }
    b->pf.b_stop = cormp_min(b->pf.b_stop, -p->a_min_mps2);
    *d_out = d;
    return 1;
}

/* STOP with a stop point at d, after its first integration (end0, where it
 * stops): the deceleration raised until it stops within d, or dyn_fail. */
static void stop_fit(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, build_t *b, double d,
                     double end0)
{
    cormp_traj_t *tr = &sc->traj[CORMP_M_STOP];
    int it;
    double v0 = w->ego.speed_mps;
    for (it = 0; it < CORMP_STOP_ITER; it++) {
        double end = it == 0 ? end0 : integrate(p, w, sc, tr, b, NULL);
        if (end <= d + 0.05 || d <= 0.05) {
            break;
        }
        if (b->pf.b_stop >= -p->a_min_mps2) {
            tr->dyn_fail = 1;
            break;
        }
        /* overshoot: scale by the ratio of distances (plus a step) */
        b->pf.b_stop = cormp_min(-p->a_min_mps2, b->pf.b_stop * cormp_max(1.1, end / cormp_max(d, 0.1)) + 0.05);
    }
    if (it == CORMP_STOP_ITER) {
        double end = integrate(p, w, sc, tr, b, NULL);
        tr->dyn_fail = (uint8_t)(end > d + 0.05);
    }
    if (d <= 0.05 && v0 > 0.1) {
        tr->dyn_fail = 1; /* already at or past the stop point while moving */
    }
}

/* The speed profile of one maneuver (STOP's fitted to its stop point). */
static void build_profile(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m, build_t *b)
{
    cormp_traj_t *tr = &sc->traj[m];

    if (m == CORMP_M_STOP) {
        double d = 0.0;
        int point = stop_begin(p, w, sc, b, &d);
        double end0 = integrate(p, w, sc, tr, b, NULL);
        if (point) {
            stop_fit(p, w, sc, b, d, end0);
        }
    } else {
        int kls_same = 0;
        (void)integrate(p, w, sc, tr, b, &kls_same);
        if (m == CORMP_M_KLA) {
            sc->kls_is_kla = (uint8_t)kls_same;
        }
    }
}

/* The path from the profile's transition distance, its samples, lanes and
 * lateral acceleration. */
static void build_end(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m, int target_lane,
                      double t_lat_s, build_t *b)
{
    cormp_traj_t *tr = &sc->traj[m];
    int n = (int)sc->n_samples, k;
    double T = (double)(n - 1) * p->dt_s, D;
    const cormp_lane_t *l0 = &w->lane[sc->ego_lane];
    const cormp_lane_t *lt = &w->lane[target_lane];

    /* Transition distance from the profile (extended at the end speed). */
    {
        double tl = t_lat_s / p->dt_s;
        int kl = (int)floor(tl);
        if (kl < n - 1) {
            double f = tl - (double)kl;
            D = tr->s[kl] + f * (tr->s[kl + 1] - tr->s[kl]);
        } else {
            D = tr->s[n - 1] + tr->v[n - 1] * (t_lat_s - T);
        }
        D = cormp_max(D, 1.0);
        {
            /* Already moving toward the target lane's centre (centring, or a
             * lane change under way that the vehicle executes faster than
             * planned), dy = that centre's offset from the ego: a cubic from
             * (0, 0, slope m0) to (D, dy, 0) does not overshoot when
             * |m0| <= 3 |dy| / D, so shorten D to that (not below 40 %). */
            double dyt = cormp_lane_y(lt, 0.0);
            if (b->path.m0 * dyt > 0.0) {
                D = cormp_max(cormp_min(D, 3.0 * fabs(dyt) / fabs(b->path.m0)), 0.4 * D);
            }
        }
    }
    tr->lc_dist_m = D;
    {
        double smax = cormp_max(D, tr->s[n - 1] + p->crowd_ahead_m + 60.0);
        int same = fabs(D - b->path.D) < 1e-9 && fabs(smax - b->path.s_max) < 1e-9;
        b->path.D = D;
        tr->path_smax_m = smax;
        if (!same) {
            path_table(&b->path, smax); /* the estimate's table is exact when D did not change */
        }
        memcpy(tr->ytab, b->path.tab, sizeof tr->ytab);
        tr->ytab_lo = b->path.lo;
        tr->ytab_hi = b->path.hi;
        /* samples from the table: linear interpolation between 33 points is
         * within about 1 cm of the cubic for a lane change (h^2 y'' / 8) */
        for (k = 0; k < n; k++) {
            tr->y[k] = path_y_fast(&b->path, tr->s[k]);
        }
        tr->y[0] = path_y(&b->path, 0.0);
    }
    {
        double dy = cormp_lane_y(lt, D) - cormp_lane_y(l0, 0.0) - b->path.off0;
        /* across the lanes: with the ego's heading off its lane (or on a
         * curve) the lanes themselves slope in ego axes; that slope is no
         * sideways move (at 0.27 rad of heading, highway-env at 16 m/s, it
         * made a change under way four times as steep as it is) */
        double dy_lane = cormp_lane_y(lt, D) - cormp_lane_y(l0, D) - b->path.off0;
        double alat = 0.0;
        tr->slope_max = 1.5 * fabs(dy) / D;
        tr->slope_lane = 1.5 * fabs(dy_lane) / D;
        int flat = !b->path.curved && l0->c[2] == 0.0 && l0->c[3] == 0.0 && lt->c[2] == 0.0 && lt->c[3] == 0.0;
        uint8_t cand[CORMP_MAX_LANES] = {0};
        int cand_ready = 0; /* cand is filled when first needed */
        for (k = 0; k < n; k++) {
            if (!flat && (k % 4 == 0 || k == n - 1)) {
                /* the peak of v^2 |y''|: every 4th sample is enough for a
                 * resource (|y''| of a cubic is linear in s) */
                alat = cormp_max(alat, tr->v[k] * tr->v[k] * fabs(path_ddy(&b->path, tr->s[k])));
            }
            if (target_lane == sc->ego_lane && tr->s[k] <= l0->x_end_m &&
                fabs(tr->y[k] - cormp_lane_y(l0, tr->s[k])) <= 0.5 * l0->width_m) {
                tr->lane[k] = (int8_t)target_lane; /* keep-lane: still in its lane */
            } else {
                if (!cand_ready) {
                    lanes_within(w, tr, n, cand);
                    cand_ready = 1;
                }
                tr->lane[k] = (int8_t)lane_at_in(w, cand, tr->s[k], tr->y[k]);
            }
        }
        tr->a_lat_peak_mps2 = alat;
    }
}

/* Any maneuver built alone; cormp_identify builds CLL with CLR and KLA with
 * KLD and STOP when it can (build_lane_changes(), build_keep_lane()), with
 * the same results. */
int cormp_build_trajectory(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m,
                           int target_lane, double t_lat_s)
{
    build_t b;
    build_begin(p, w, sc, m, target_lane, t_lat_s, &b);
    build_profile(p, w, sc, m, &b);
    build_end(p, w, sc, m, target_lane, t_lat_s, &b);
    return 0;
}

/* CLL and CLR built together (both target lanes exist): their profiles
 * integrated side by side (integrate2()), the same results as building one
 * after the other. */
static void build_lane_changes(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int target_l,
                               int target_r, double t_lat_s)
{
    build_t a, b;
    integ_t ia, ib;
    build_begin(p, w, sc, CORMP_M_CLL, target_l, t_lat_s, &a);
    build_begin(p, w, sc, CORMP_M_CLR, target_r, t_lat_s, &b);
    integ_init(&ia, p, w, &sc->traj[CORMP_M_CLL], &a);
    integ_init(&ib, p, w, &sc->traj[CORMP_M_CLR], &b);
    integrate2(p, sc, (int)sc->n_samples, &ia, &ib);
    build_end(p, w, sc, CORMP_M_CLL, target_l, t_lat_s, &a);
    build_end(p, w, sc, CORMP_M_CLR, target_r, t_lat_s, &b);
}

/* KLA, KLD and STOP built together on the ego's lane: the three profiles
 * integrated side by side (STOP's first integration; it goes on alone when
 * it has to fit a stop point), the same results as one after the other. */
static void build_keep_lane(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int target,
                            double t_lat_s)
{
    build_t a, b, c;
    integ_t ia, ib, ic;
    int kls_same = 0, point;
    double d = 0.0, end0;
    const int n = (int)sc->n_samples;
    build_begin(p, w, sc, CORMP_M_KLA, target, t_lat_s, &a);
    build_begin(p, w, sc, CORMP_M_KLD, target, t_lat_s, &b);
    build_begin(p, w, sc, CORMP_M_STOP, target, t_lat_s, &c);
    point = stop_begin(p, w, sc, &c, &d);
    integ_init(&ia, p, w, &sc->traj[CORMP_M_KLA], &a);
    integ_init(&ib, p, w, &sc->traj[CORMP_M_KLD], &b);
    integ_init(&ic, p, w, &sc->traj[CORMP_M_STOP], &c);
    end0 = integrate3(p, sc, n, &ia, &ib, &ic, &kls_same);
    sc->kls_is_kla = (uint8_t)kls_same;
    if (point) {
        stop_fit(p, w, sc, &c, d, end0);
    }
    build_end(p, w, sc, CORMP_M_KLA, target, t_lat_s, &a);
    build_end(p, w, sc, CORMP_M_KLD, target, t_lat_s, &b);
    build_end(p, w, sc, CORMP_M_STOP, target, t_lat_s, &c);
}

/* ---- feasibility rules ---- */

static int rule_lane(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc, int m, int target,
                     const cormp_traj_t *tr, int no_abort_start)
{
    int n = (int)sc->n_samples;
    double front_end = tr->s[n - 1] + 0.5 * w->ego.length_m;
    double out_of_it = tr->lc_dist_m; /* what changing out of the target lane again takes */
    if (no_abort_start) {
        /* A change that will not be aborted ends in the target lane whatever
         * happens: its end point, not the horizon's, and the dwell after it
         * before the change out can start (else a change started at the
         * margin fails this rule a cycle later, and is held into a lane that
         * ends before the ego can leave it). */
        front_end = cormp_max(tr->s[n - 1], tr->lc_dist_m) + 0.5 * w->ego.length_m;
        out_of_it = tr->lc_dist_m + w->ego.speed_mps * p->lc_dwell_s;
    }
    if (target < 0) {
        return CORMP_REJ_NO_LANE;
    }
    if (cormp_lane_really_ends(w, target) && front_end > w->lane[target].x_end_m + 1e-6) {
        return CORMP_REJ_NO_LANE; /* the lane ends within the maneuver */
    }
    if (is_lateral(m) && target != sc->ap_lane && cormp_lane_really_ends(w, target) &&
        front_end + out_of_it > w->lane[target].x_end_m + 1e-6) {
        /* a lane that ends (a merge, a turning lane the route does not take)
         * before the ego, once in it, could change out of it again: it would
         * be caught at its end (the route's own lane excepted) */
        return CORMP_REJ_NO_LANE;
    }
    if (is_lateral(m) && w->lane[target].x_start_m > 0.5 * tr->lc_dist_m) {
        return CORMP_REJ_NO_LANE; /* it begins too far ahead to move into it */
    }
    return CORMP_REJ_NONE;
}

static int rule_lateral(const cormp_world_t *w, const cormp_scene_t *sc, int m, int target,
                        const cormp_lat_ctx_t *lat)
{
    const cormp_lane_t *l0 = &w->lane[sc->ego_lane];
    const cormp_lane_t *lt = &w->lane[target];
    if (lt->type == CORMP_LANE_SHOULDER || lt->type == CORMP_LANE_EMERGENCY) {
        return CORMP_REJ_LANE_TYPE;
    }
    if (lt->restricted || lt->type == CORMP_LANE_BUS) {
        return CORMP_REJ_RESTRICTED;
    }
    if (m == CORMP_M_CLL ? (crossing_forbidden(l0->mark_left) || crossing_forbidden(lt->mark_right))
                         : (crossing_forbidden(l0->mark_right) || crossing_forbidden(lt->mark_left))) {
        return CORMP_REJ_SOLID_LINE;
    }
    if (lat != NULL && lat->dwell_active && lat->committed != m) {
        return CORMP_REJ_DWELL;
    }
    if (lat != NULL && lat->committed >= 0 && lat->committed != m) {
        return CORMP_REJ_COMMITTED;
    }
    return CORMP_REJ_NONE;
}

/* Never above the limit of the lane the ego is in at that sample, except
 * while decelerating toward it (the ego started above it). */
static int rule_speed(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc,
                      const cormp_traj_t *tr)
{
    int k, n = (int)sc->n_samples;
    double v_top = -1e300, lim_low = 1e300;
    /* At or below the lowest limit of any lane all along (the usual case):
     * no sample can be over its lane's limit (a NaN sample is never over it,
     * here or below). */
    {
        /* two interleaved chains (independent: in parallel), each skipping a
         * NaN as one chain would; the test below is the same for -0 and +0 */
        double v_odd = -1e300;
        for (k = 0; k + 1 < n; k += 2) {
            v_top = tr->v[k] > v_top ? tr->v[k] : v_top;
            v_odd = tr->v[k + 1] > v_odd ? tr->v[k + 1] : v_odd;
        }
        if (k < n) {
            v_top = tr->v[k] > v_top ? tr->v[k] : v_top;
        }
        v_top = v_odd > v_top ? v_odd : v_top;
    }
    for (k = 0; k < (int)w->n_lane; k++) {
        double lim = w->lane[k].speed_limit_mps + p->speed_tol_mps + 1e-9;
        lim_low = lim < lim_low ? lim : lim_low;
    }
    if (v_top <= lim_low) {
        return CORMP_REJ_NONE;
    }
    for (k = 0; k < n; k++) {
        int l = tr->lane[k] >= 0 ? tr->lane[k] : sc->ego_lane;
        if (tr->v[k] > w->lane[l].speed_limit_mps + p->speed_tol_mps + 1e-9) {
            /* the one exception: still in the lane it started in, above that
             * lane's limit, and slowing down toward it */
            int decreasing = l == sc->ego_lane && ((k == 0) ? (tr->a[0] < 0.0) : (tr->v[k] < tr->v[k - 1]));
            if (!decreasing) {
                return CORMP_REJ_SPEED_LIMIT;
            }
        }
    }
    return CORMP_REJ_NONE;
}

static int rule_dynamics(const cormp_params_t *p, const cormp_scene_t *sc, int m, const cormp_traj_t *tr)
{
    int k, n = (int)sc->n_samples;
    if (tr->dyn_fail) {
        return CORMP_REJ_DYNAMICS;
    }
    {
        /* the lowest and highest acceleration against the bounds (a NaN
         * sample is skipped, as the comparisons skip it) */
        double lo = p->a_min_mps2 - 1e-9, hi = p->a_max_mps2 + 1e-9, a_lo = lo, a_hi = hi;
        for (k = 0; k + 1 < n; k++) {
            a_lo = tr->a[k] < a_lo ? tr->a[k] : a_lo;
            a_hi = tr->a[k] > a_hi ? tr->a[k] : a_hi;
        }
        if (a_lo < lo || a_hi > hi) {
            return CORMP_REJ_DYNAMICS;
        }
    }
    if (is_lateral(m) && tr->slope_lane > CORMP_LC_SLOPE_MAX) {
        return CORMP_REJ_DYNAMICS;
    }
    return CORMP_REJ_NONE;
}

/* Stop lines: the front bumper crossing the line of a light that controls
 * the lane the ego is in at that moment. Lines already behind the front
 * bumper are ignored (the ego is through). */
static int rule_lights(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc,
                       const cormp_traj_t *tr)
{
    int i, k, n = (int)sc->n_samples, amber = 0;
    double hx_e = 0.5 * w->ego.length_m;
    for (i = 0; i < (int)w->n_light; i++) {
        const cormp_light_t *lt = &w->light[i];
        double x = lt->stop_line_x_m;
        if (lt->state == CORMP_LIGHT_GREEN || x < hx_e) {
            continue;
        }
        for (k = 1; k < n; k++) {
            int l = tr->lane[k] >= 0 ? tr->lane[k] : sc->ego_lane;
            if (tr->s[k - 1] + hx_e < x && tr->s[k] + hx_e >= x) {
                if (w->lane[l].id != lt->lane_id) {
                    break;
                }
                if (lt->state == CORMP_LIGHT_AMBER) {
                    double d = x - hx_e;
                    double need = w->ego.speed_mps * w->ego.speed_mps / (2.0 * cormp_max(d, 0.01));
                    if (need <= p->amber_decel_mps2) {
                        amber = 1;
                    }
                } else {
                    return CORMP_REJ_RED_LIGHT; /* red or unknown */
                }
                break;
            }
        }
    }
    return amber ? CORMP_REJ_AMBER_LIGHT : CORMP_REJ_NONE;
}

static int rule_crosswalk(const cormp_world_t *w, const cormp_scene_t *sc, const cormp_traj_t *tr)
{
    int i, k, n = (int)sc->n_samples;
    double hx_e = 0.5 * w->ego.length_m, hy_e = 0.5 * w->ego.width_m;
    for (i = 0; i < (int)w->n_crosswalk; i++) {
        const cormp_crosswalk_t *c = &w->crosswalk[i];
        if (!sc->cw_occupied[i] || c->x_near_m < hx_e) {
            continue;
        }
        for (k = 0; k < n; k++) {
            if (tr->s[k] + hx_e > c->x_near_m) {
                if (tr->y[k] - hy_e <= c->y_left_m && tr->y[k] + hy_e >= c->y_right_m) {
                    return CORMP_REJ_CROSSWALK;
                }
                break;
            }
        }
    }
    return CORMP_REJ_NONE;
}

/* Time to collision with the relative deceleration of the ego's own
 * profile (the modified TTC of Ozbay et al. 2008): gap = c t - d t^2 / 2 with
 * closing speed c and closing deceleration d (objects move at constant
 * velocity, so d is the ego's braking toward an object ahead, or its
 * acceleration away from one behind). A conflict that the profile itself
 * resolves (c^2 / 2d < gap) has no TTC; plain gap / c when d <= 0. */
static double ttc_of(double gap, double c, double d)
{
    double disc;
    if (d <= 1e-9) {
        return gap / c;
    }
    disc = c * c - 2.0 * d * gap;
    if (disc < 0.0) {
        return CORMP_FAR;
    }
    return (c - sqrt(disc)) / d;
}

/* Reach along x of one side of an object (ahead or behind), given what the
 * pass has found so far: a sample whose longitudinal clearance exceeds it
 * cannot change any result. No overlap (clearance >= inflate_lon + unc), TTC
 * not below ttc_min (TTC >= clearance / closing and closing <= c), mu_lon not
 * below safety (gap >= clearance - unc_max and RSS distance <= d). The
 * relative and absolute slacks absorb rounding; the TTC's is wider because
 * ttc_of's (c - sqrt(c^2 - 2 d gap)) / d cancels when d gap << c^2. Never
 * above `far`, the bound without these results (mu_lon = 1, TTC above its
 * limit), so a sample skipped here changes neither a value nor a decision. */
static inline double reach_of(double d, double c, double safety, double ttc_min, double inflate_lon, double unc_max,
                              double far)
{
    double r = cormp_max(safety * d * (1.0 + 1e-9), ttc_min * c * (1.0 + 1e-3));
    r = cormp_max(r, inflate_lon) + unc_max + 1e-9;
    return cormp_min(r, far);
}

/* The same for a follower, which only matters through mu_lon (no overlap,
 * TTC or gap is taken against it): a sample whose clearance exceeds this has
 * gap / d >= safety for every d up to the largest RSS distance d_max in
 * play. Never above the bound `far` computed without it. */
static inline double follower_reach(double d_max, double safety, double unc_max, double far)
{
    return cormp_min(safety * d_max * (1.0 + 1e-9) + unc_max + 1e-9, far);
}

/* An object's reach ahead and behind (d_*, c_*: its RSS distance and
 * closing speed against the ego's fastest and slowest speed) from the
 * safety, TTC and gap found so far, never above *thr_a, *thr_b (first the
 * bounds without them, far_*). Ahead, a clearance not below the min gap
 * cannot lower it either; against a follower no overlap, TTC or gap is
 * taken: only a clearance below safety * d (plus the uncertainty) matters. */
static void object_reach(const cormp_params_t *p, int follower, double d_a, double c_a, double d_b, double c_b,
                         double safety, double ttc_min, double gap_min, double unc_max, double far_ahead,
                         double far_behind, double *thr_a, double *thr_b)
{
    double a = cormp_min(*thr_a, cormp_max(reach_of(d_a, c_a, safety, ttc_min, p->inflate_lon_m, unc_max, far_ahead),
                                           gap_min));
    double b = cormp_min(*thr_b, reach_of(d_b, c_b, safety, ttc_min, p->inflate_lon_m, unc_max, far_behind));
    if (follower) {
        a = follower_reach(d_a, safety, unc_max, a);
        b = follower_reach(d_b, safety, unc_max, b);
    }
    *thr_a = a;
    *thr_b = b;
}

/* One pass over the predicted objects: collision, TTC, min gap and the
 * safety resource (evaluation.c documents its formula). Objects whose whole
 * sweep stays laterally clear of the ego's sweep by more than the largest
 * margin in play are skipped: they cannot collide, have no TTC and leave
 * mu_lat = 1. */
static int rule_objects(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m, cormp_traj_t *tr,
                        cormp_eval_t *ev)
{
    int i, k, n = (int)sc->n_samples, collide = 0, curved;
    /* a meeting-point clearance above this changes nothing (mu_lat = 1, no TTC) */
    const double lat_need = cormp_max(p->safe_lat_m, p->inflate_lat_m);
    double hx_e = 0.5 * w->ego.length_m;
    double hy_e = 0.5 * w->ego.width_m + (is_lateral(m) ? hx_e * tr->slope_max : 0.0);
    double ylo = tr->y[0], yhi = tr->y[0], T = (double)(n - 1) * p->dt_s;
    double ttc_min = CORMP_FAR, gap_min = CORMP_FAR, safety = 1.0;
    int ttc_ahead = 0;
    double margin = cormp_max(p->safe_lat_m, p->inflate_lat_m);
    /* The ego at standstill and staying there (STOP, or a keep-lane profile
     * held at 0 behind a lead): an overlap with this trajectory is an object
     * moving into the standing ego, or one that overlaps it already now. No
     * maneuver of the ego's avoids either by standing still less, and the
     * none-feasible fallback would be this same standstill under an emergency
     * flag: such overlaps and TTCs are recorded (safety 0, ttc_min_s) but do
     * not reject it. A maneuver that moves the ego is judged as always. */
    const int standing = w->ego.speed_mps < CORMP_STOPPED_MPS && tr->s[n - 1] <= CORMP_STANDING_M;
    path_t path;
    memset(&path, 0, sizeof path);
    path.l0 = &w->lane[sc->ego_lane];
    path.lt = &w->lane[tr->target_lane];
    path.off0 = -cormp_lane_y(path.l0, 0.0);
    path.m0 = sc->m0;
    path.D = tr->lc_dist_m;
    path.s_max = tr->path_smax_m;
    path.inv_ds = (double)PATH_TAB / path.s_max;
    memcpy(path.tab, tr->ytab, sizeof path.tab);
    const double tlo = tr->ytab_lo, thi = tr->ytab_hi; /* path_table()'s bounds of this table */
    int flat_path;
    /* the path's tangent per table segment, for normal_clearance(), when first needed */
    double seg_tx[PATH_TAB], seg_ty[PATH_TAB];
    int seg_ok = 0;
    {
        /* a path that stays within 5 cm laterally: the meeting point is
         * where the ego is now, no table lookup needed */
        curved = thi - tlo > 0.05;
        flat_path = thi == tlo;
        path.curved = curved;
        path.range = cormp_max(thi - path.tab[0], path.tab[0] - tlo);
    }
    double v_hi = tr->v[0], v_lo = tr->v[0];
    double ds_lo = 1e30, ds_hi = -1e30; /* range of the ego's advance per sample */
    uint8_t order[CORMP_MAX_OBJECTS];
    double seps[CORMP_MAX_OBJECTS];
    int n_rel = 0, oi;
    for (k = 1; k < n; k++) {
        ylo = cormp_min(ylo, tr->y[k]);
        yhi = cormp_max(yhi, tr->y[k]);
        v_hi = cormp_max(v_hi, tr->v[k]);
        v_lo = cormp_min(v_lo, tr->v[k]);
        ds_lo = cormp_min(ds_lo, tr->s[k] - tr->s[k - 1]);
        ds_hi = cormp_max(ds_hi, tr->s[k] - tr->s[k - 1]);
    }
    if (n < 2) {
        ds_lo = ds_hi = 0.0;
    }
    /* Per-sample terms shared by every object: uncertainty growth, and the
     * ego's halves of the RSS distance (as the rear and as the front car). */
    const double *g_unc = sc->g_unc, *g_lat = sc->g_lat; /* the same for every maneuver */
    double rr_ego[CORMP_MAX_SAMPLES], rf_ego[CORMP_MAX_SAMPLES];
    for (k = 0; k < n; k++) {
        rr_ego[k] = cormp_rss_rear(p, tr->v[k]);
        rf_ego[k] = cormp_rss_front(p, tr->v[k]);
    }
    /* meeting points lie on the path beyond the horizon too (its table's
     * bounds; a -0/+0 bound cannot matter: hy_e > 0 is added first) */
    ylo = cormp_min(ylo, tlo);
    yhi = cormp_max(yhi, thi);
    const double rr_hi = cormp_rss_rear(p, v_hi), rf_lo = cormp_rss_front(p, v_lo);
    /* Objects laterally within reach, nearest first (insertion sort). */
    for (i = 0; i < (int)sc->n_pred; i++) {
        const cormp_pred_t *pr = &sc->pred[i];
        double unc_max = pr->unc0_m + cormp_min(p->growth_mps * T, p->growth_lat_max_m); /* lateral */
        double sep = cormp_max(pr->ymin - pr->hy - (yhi + hy_e), (ylo - hy_e) - (pr->ymax + pr->hy));
        int j = n_rel - 1;
        if (sep > margin + unc_max) {
            continue;
        }
        while (j >= 0 && seps[j] > sep) {
            seps[j + 1] = seps[j];
            order[j + 1] = order[j];
            j--;
        }
        seps[j + 1] = sep;
        order[j + 1] = (uint8_t)i;
        n_rel++;
    }
    for (oi = 0; oi < n_rel && !collide; oi++) {
        const cormp_pred_t *pr = &sc->pred[order[oi]];
        double unc_max = pr->unc0_m + p->growth_mps * T;
        double ulat_max = pr->unc0_m + cormp_min(p->growth_mps * T, p->growth_lat_max_m);
        double sep = seps[oi];
        double lat_cap;
        /* Clear by at least the collision margin all along: it can only
         * matter through mu_lat >= (sep - unc) / safe_lat; skip it when that
         * cannot go below the safety found so far. */
        if (sep >= p->inflate_lat_m + ulat_max && (sep - ulat_max) / p->safe_lat_m >= safety) {
            continue;
        }
        /* Longitudinal bounds beyond which a sample adds nothing: mu_lon = 1
         * (gap over the largest RSS distance in play), TTC above its limit,
         * no overlap. */
        double rr_obj = pr->rss_rear_m, rf_obj = pr->rss_front_m;
        /* rss(v_hi, vo) and rss(vo, v_lo) from their halves */
        double far_ahead = cormp_max(cormp_max(rr_hi - rf_obj, 0.0), p->ttc_min_s * (v_hi - pr->vx));
        double far_behind = cormp_max(cormp_max(rr_obj - rf_lo, 0.0), p->ttc_min_s * (pr->vx - v_lo));
        far_ahead = cormp_max(far_ahead, p->inflate_lon_m) + unc_max;
        far_behind = cormp_max(far_behind, p->inflate_lon_m) + unc_max;
        /* The same bounds tightened by the safety, TTC and gap found so far
         * (over the objects before this one, nearest first; fixed for this
         * object, which keeps the sample loop as lean as before). Ahead, a
         * clearance not below the min gap cannot lower it either. */
        const double d_a = cormp_max(rr_hi - rf_obj, 0.0), d_b = cormp_max(rr_obj - rf_lo, 0.0);
        const double c_a = v_hi - pr->vx, c_b = pr->vx - v_lo;
        double thr_a = far_ahead, thr_b = far_behind;
        object_reach(p, pr->follower, d_a, c_a, d_b, c_b, safety, ttc_min, gap_min, unc_max, far_ahead, far_behind,
                     &thr_a, &thr_b);
        /* whole object out of reach along x over the horizon */
        if (pr->xmin - tr->s[n - 1] - pr->hx - hx_e > thr_a || 0.0 - pr->xmax - pr->hx - hx_e > thr_b) {
            continue;
        }
        /* Side by side now, laterally clear by less than the margin (dense
         * traffic, wide vehicles in narrow lanes): no maneuver can change the
         * present, so the collision margin for this object is half of the
         * clearance it has now; a maneuver that halves it collides. */
        lat_cap = side_by_side_margin(pr, tr->y[0], hx_e, hy_e, p->inflate_lon_m);
        if (pr->follower && n > 1) {
            /* A follower only matters through the safety resource (no
             * overlap, TTC or gap is taken against it): the minimum over its
             * samples, in any order. Its last sample (its nearest when it
             * closes in) is taken first, the same arithmetic as in the loop
             * below (which takes it again: a minimum does not change), and
             * the bounds are tightened by what it gives, so that the loop
             * skips the samples that cannot go below it. */
            double dx, lonc, ulat, latc, lat_meet, mu_lat;
            k = n - 1;
            dx = pr->x[k] - tr->s[k];
            lonc = fabs(dx) - pr->hx - hx_e;
            if (lonc <= (dx > 0.0 ? thr_a : thr_b)) {
                ulat = pr->unc0_m + g_lat[k];
                latc = fabs(pr->y[k] - tr->y[k]) - pr->hy - hy_e;
                lat_meet = latc;
                if (dx > 0.0 && curved && latc - path.range < lat_need + ulat) {
                    double ym = path_y_fast(&path, tr->s[k] + cormp_max(lonc, 0.0));
                    lat_meet = fabs(pr->y[k] - ym) - pr->hy - hy_e;
                }
                mu_lat = mu_lat_of(lat_meet - ulat, p->safe_lat_m);
                if (mu_lat < safety) {
                    double gap = lonc - (pr->unc0_m + g_unc[k]), d, mu_lon;
                    if (gap <= 0.0) {
                        mu_lon = 0.0;
                    } else {
                        d = dx > 0.0 ? rr_ego[k] - rf_obj : rr_obj - rf_ego[k];
                        mu_lon = d <= 0.0 ? 1.0 : (gap >= d ? 1.0 : gap / d);
                    }
                    mu_lon = cormp_max(mu_lon, mu_lat);
                    if (mu_lon < safety) {
                        safety = mu_lon;
                        thr_a = follower_reach(d_a, safety, unc_max, thr_a);
                        thr_b = follower_reach(d_b, safety, unc_max, thr_b);
                    }
                }
            }
        }
        /* Coarse skip along x: the longitudinal clearance changes by at most
         * `rate` per sample (the object's constant step in x against the
         * ego's smallest and largest step), so a sample that is out of reach
         * by a slack of j * rate rules out the next j samples too: they are
         * skipped without looking at them (the same samples the per-sample
         * test below would skip). */
        double step_x = n > 1 ? (pr->x[n - 1] - pr->x[0]) / (double)(n - 1) : 0.0;
        double rate = cormp_max(fabs(step_x - ds_lo), fabs(step_x - ds_hi)) * 1.001 + 1e-6;
        double inv_rate = 0.0; /* 0.999 / rate, when first needed */
        double far_max = cormp_max(thr_a, thr_b) + 1e-6;
        double safety0 = safety, ttc0 = ttc_min, gap0 = gap_min; /* what the bounds were made from */
        k = -1;
        while (k < n - 1) { /* a while loop: the skip below moves k on */
            double dx, lonc, unc, ulat, lat_m, latc_ax, latc, lat_meet, mu_lat;
            int meet;
            k++;
            dx = pr->x[k] - tr->s[k];
            lonc = fabs(dx) - pr->hx - hx_e;
            if (lonc > (dx > 0.0 ? thr_a : thr_b)) {
                double slack = lonc - far_max;
                if (slack > rate) {
                    if (inv_rate == 0.0) {
                        inv_rate = 0.999 / rate;
                    }
                    k += (int)cormp_min(slack * inv_rate, (double)n);
                }
                continue;
            }
            unc = pr->unc0_m + g_unc[k];
            ulat = pr->unc0_m + g_lat[k];
            lat_m = cormp_min(p->inflate_lat_m + ulat, lat_cap);
            latc_ax = fabs(pr->y[k] - tr->y[k]) - pr->hy - hy_e;
            latc = latc_ax;
            lat_meet = latc_ax;
            meet = dx > 0.0 && curved && latc_ax - path.range < lat_need + ulat;
            if (meet) {
                /* lateral clearance where the ego's path reaches the object: a
                 * lane change that will have left the lane by then is clear */
                double ym = path_y_fast(&path, tr->s[k] + cormp_max(lonc, 0.0));
                lat_meet = fabs(pr->y[k] - ym) - pr->hy - hy_e;
            }
            mu_lat = mu_lat_of(lat_meet - ulat, p->safe_lat_m);
            /* The clearance across the path can only raise latc above
             * latc_ax, and lat_meet with it where no meeting point was
             * taken. It is needed only where that can change something:
             * latc_ax within the collision margin, or, without a meeting
             * point, a mu_lat below the safety found so far; else every test
             * below comes out the same with latc_ax. A keep-lane path with a
             * constant table (tangent (1, 0) at every sample) projects the
             * object at least as wide as its box's hy (lon_m >= 0, the same
             * products) and the ego as hy_e: the normal clearance cannot
             * exceed latc_ax there, no need to compute it. */
            if (latc_ax < lat_need + ulat && !(flat_path && !is_lateral(m)) &&
                (latc_ax < lat_m || (!meet && mu_lat < safety))) {
                int seg = path_segment(&path, tr->s[k]);
                if (!seg_ok) {
                    path_tangents(&path, seg_tx, seg_ty);
                    seg_ok = 1;
                }
                /* With a meeting point latc only counts through latc < lat_m
                 * (lat_meet and mu_lat do not take it): below lat_m is enough */
                latc = normal_clearance(pr, tr, n, k, seg_tx[seg], seg_ty[seg], 0.5 * w->ego.width_m,
                                        p->inflate_lon_m + unc, latc_ax, meet ? lat_m : -1e300);
                if (!meet) {
                    lat_meet = latc;
                    mu_lat = mu_lat_of(lat_meet - ulat, p->safe_lat_m);
                }
            }
            if (mu_lat >= safety && latc >= lat_m) {
                continue; /* laterally clear: no overlap, no TTC, no gap, cannot lower the safety */
            }
            if (!pr->follower && latc < lat_m) {
                double closing = dx > 0.0 ? tr->v[k] - pr->vx : pr->vx - tr->v[k];
                if (lonc < p->inflate_lon_m + unc) {
                    if (standing) {
                        safety = 0.0; /* recorded, not a rejection (see `standing`) */
                        continue;
                    }
                    collide = 1; /* rejected: the remaining objects cannot change that */
                    tr->col_k = (int16_t)k;
                    tr->threat_ahead = (uint8_t)(dx - pr->hx > 0.0); /* its rear ahead of the ego's centre */
                    break;
                }
                /* TTC where the paths meet: for an object ahead, the lateral
                 * overlap is taken where the ego's path reaches it (a lane
                 * change that will have left the lane by then is no conflict);
                 * footprints inflated by inflate_lat_m only, the uncertainty
                 * growth belongs to the overlap test above. */
                if (closing > 1e-6 && lat_meet < p->inflate_lat_m) {
                    double ttc = ttc_of(cormp_max(lonc, 0.0), closing, dx > 0.0 ? -tr->a[k] : tr->a[k]);
                    if (ttc < ttc_min) {
                        ttc_min = ttc;
                        ttc_ahead = dx > 0.0;
                    }
                }
                if (dx > 0.0) {
                    gap_min = cormp_min(gap_min, lonc);
                }
            }
            if (mu_lat < safety) {
                /* min(safety, max(mu_lon, mu_lat)) cannot change when mu_lat >= safety */
                double gap = lonc - unc, d, mu_lon;
                if (gap <= 0.0) {
                    mu_lon = 0.0;
                } else {
                    d = dx > 0.0 ? rr_ego[k] - rf_obj : rr_obj - rf_ego[k]; /* rss() from its halves */
                    /* cormp_mu_safety_pair, inlined (gap >= d > 0: gap / d >= 1) */
                    mu_lon = d <= 0.0 ? 1.0 : (gap >= d ? 1.0 : gap / d);
                }
                mu_lon = cormp_max(mu_lon, mu_lat);
                safety = cormp_min(safety, mu_lon);
            }
            if ((k & 15) == 0 && (safety < safety0 || ttc_min < ttc0 || gap_min < gap0)) {
                /* At samples 0, 16, 32, ... the bounds above again, from the
                 * results found since they were made: a lead or follower
                 * that the first samples put at its nearest skips the rest.
                 * The results only go down, so a sample skipped with the
                 * tighter bounds could not lower any of them, as above; more
                 * often than every 16th sample costs more than it skips. */
                safety0 = safety;
                ttc0 = ttc_min;
                gap0 = gap_min;
                object_reach(p, pr->follower, d_a, c_a, d_b, c_b, safety, ttc_min, gap_min, unc_max, far_ahead,
                             far_behind, &thr_a, &thr_b);
                far_max = cormp_max(thr_a, thr_b) + 1e-6;
            }
        }
    }
    ev->ttc_min_s = ttc_min;
    ev->min_gap_m = gap_min;
    tr->mu_safety = safety;
    if (!collide) {
        tr->threat_ahead = (uint8_t)ttc_ahead;
    }
    if (collide) {
        return CORMP_REJ_COLLISION;
    }
    if (ttc_min < p->ttc_min_s && !standing) {
        return CORMP_REJ_TTC;
    }
    return CORMP_REJ_NONE;
}

/* Rule CUT_IN, for a lane change the platform cannot abort (lc_abortable
 * 0), before it starts: every vehicle in the target lane that is not wholly
 * ahead of the ego must be at least its RSS distance (as the rear car, at
 * its speed, against the ego's) behind the ego's rear. The prediction lets a
 * faster car alongside or just behind pass before the ego moves over; a
 * driver who sees the ego signal may brake to let it in instead, and an
 * abort that the platform does not execute is no way out of its path.
 * Pedestrians and static objects do not close in from behind. */
static int rule_cut_in(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc,
                       const cormp_traj_t *tr)
{
    int i;
    double hx_e = 0.5 * w->ego.length_m;
    double front = cormp_rss_front(p, w->ego.speed_mps);
    for (i = 0; i < (int)sc->n_pred; i++) {
        const cormp_pred_t *pr = &sc->pred[i];
        double gap, d;
        if (pr->lane != tr->target_lane || pr->cls == CORMP_CLASS_PEDESTRIAN || pr->cls == CORMP_CLASS_STATIC ||
            pr->x[0] - pr->hx >= hx_e) {
            continue; /* another lane, not a vehicle, or wholly ahead */
        }
        gap = -hx_e - (pr->x[0] + pr->hx); /* the ego's rear to its front */
        d = cormp_max(0.0, pr->rss_rear_m - front);
        if (gap < d) {
            return CORMP_REJ_CUT_IN;
        }
    }
    return CORMP_REJ_NONE;
}

static int target_of(const cormp_scene_t *sc, const cormp_world_t *w, int m)
{
    if (m == CORMP_M_CLL) {
        return cormp_lane_of_rel(sc, (int)w->lane[sc->ego_lane].rel_index + 1);
    }
    if (m == CORMP_M_CLR) {
        return cormp_lane_of_rel(sc, (int)w->lane[sc->ego_lane].rel_index - 1);
    }
    return sc->ego_lane;
}

/* Two keep-lane maneuvers with the same trajectory (KLA and KLS cruising at
 * the limit, or both capped by the same lead) pass the same rules with the
 * same results: the earlier one's are reused. */
static int same_trajectory(const cormp_traj_t *a, const cormp_traj_t *b, int n)
{
    size_t bytes = (size_t)n * sizeof(double);
    return a->target_lane == b->target_lane && a->dyn_fail == b->dyn_fail && a->lc_dist_m == b->lc_dist_m &&
           memcmp(a->s, b->s, bytes) == 0 && memcmp(a->v, b->v, bytes) == 0 && memcmp(a->a, b->a, bytes) == 0 &&
           memcmp(a->y, b->y, bytes) == 0;
}

void cormp_identify(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc, int m,
                    const cormp_lat_ctx_t *lat, cormp_eval_t evals[CORMP_N_MANEUVERS])
{
    int target = target_of(sc, w, m);
    int rej = CORMP_REJ_NONE, n = (int)sc->n_samples;
    /* a lane change the platform will not abort, not yet begun: CUT_IN and
     * the longer NO_LANE reach apply */
    const int no_abort_start = is_lateral(m) && p->lc_abortable == 0.0 && (lat == NULL || lat->committed != m);
    cormp_traj_t *tr = &sc->traj[m];
    cormp_eval_t *ev = &evals[m];

    memset(ev, 0, sizeof *ev);
    ev->ttc_min_s = CORMP_FAR;
    ev->min_gap_m = CORMP_FAR;
    tr->mu_safety = 0.0;
    tr->col_k = -1;
    tr->threat_ahead = 0;
    if (target < 0) {
        ev->reject = CORMP_REJ_NO_LANE;
        ev->target_lane_rel = (int8_t)(m == CORMP_M_CLL ? 1 : -1);
        tr->target_lane = -1;
        return;
    }
    if (m == CORMP_M_KLS && sc->kls_is_kla && sc->traj[CORMP_M_KLA].target_lane == target) {
        /* the same profile from the same state on the same path: KLA's trajectory */
        *tr = sc->traj[CORMP_M_KLA];
    } else if (sc->built[m]) {
        /* built with CLL's or KLA's, from the same inputs */
    } else {
        const double t_lat = lat != NULL ? lat->t_lat_s : p->lc_duration_s;
        /* CLR is built with CLL, and KLD and STOP with KLA (on inputs that
         * do not depend on the others' identification) */
        int target_b = m == CORMP_M_CLL ? target_of(sc, w, CORMP_M_CLR) : -1;
        if (m == CORMP_M_KLA) {
            build_keep_lane(p, w, sc, target, t_lat);
            sc->built[CORMP_M_KLD] = 1;
            sc->built[CORMP_M_STOP] = 1;
        } else if (target_b >= 0) {
            build_lane_changes(p, w, sc, target, target_b, t_lat);
            sc->built[CORMP_M_CLR] = 1;
        } else {
            (void)cormp_build_trajectory(p, w, sc, m, target, t_lat);
        }
    }
    ev->target_lane_rel = w->lane[target].rel_index;
    ev->target_speed_mps = tr->v[n - 1];
    ev->accel_mps2 = tr->a[0];
    ev->end_s_m = tr->s[n - 1];
    {
        path_t pa;
        double D = tr->lc_dist_m, y3;
        memset(&pa, 0, sizeof pa);
        pa.l0 = &w->lane[sc->ego_lane];
        pa.lt = &w->lane[target];
        pa.off0 = -cormp_lane_y(pa.l0, 0.0);
        pa.m0 = sc->m0;
        pa.D = D;
        y3 = path_y(&pa, D);
        /* Bezier form of the path: end points, and inner points along the
         * end tangents (start: lane slope + heading; end: target lane slope). */
        ev->ctrl_x_m[0] = 0.0;
        ev->ctrl_x_m[1] = D / 3.0;
        ev->ctrl_x_m[2] = 2.0 * D / 3.0;
        ev->ctrl_x_m[3] = D;
        ev->ctrl_y_m[0] = tr->y[0];
        ev->ctrl_y_m[1] = tr->y[0] + (cormp_lane_dy(pa.l0, 0.0) + pa.m0) * D / 3.0;
        ev->ctrl_y_m[2] = y3 - cormp_lane_dy(pa.lt, D) * D / 3.0;
        ev->ctrl_y_m[3] = y3;
    }
    if (!is_lateral(m)) {
        int q;
        for (q = CORMP_M_KLA; q < m; q++) { /* identified earlier in this cycle */
            if (same_trajectory(&sc->traj[q], tr, n)) {
                ev->reject = evals[q].reject;
                ev->feasible = evals[q].feasible;
                ev->ttc_min_s = evals[q].ttc_min_s;
                ev->min_gap_m = evals[q].min_gap_m;
                tr->mu_safety = sc->traj[q].mu_safety;
                tr->col_k = sc->traj[q].col_k;
                tr->threat_ahead = sc->traj[q].threat_ahead;
                return;
            }
        }
    }
    rej = rule_lane(p, w, sc, m, target, tr, no_abort_start);
    if (rej == CORMP_REJ_NONE && is_lateral(m)) {
        rej = rule_lateral(w, sc, m, target, lat);
    }
    if (rej == CORMP_REJ_NONE) {
        rej = rule_speed(p, w, sc, tr);
    }
    if (rej == CORMP_REJ_NONE) {
        rej = rule_dynamics(p, sc, m, tr);
    }
    if (rej == CORMP_REJ_NONE) {
        rej = rule_lights(p, w, sc, tr);
    }
    if (rej == CORMP_REJ_NONE) {
        rej = rule_crosswalk(w, sc, tr);
    }
    if (rej == CORMP_REJ_NONE) {
        rej = rule_objects(p, w, sc, m, tr, ev);
    }
    if (rej == CORMP_REJ_NONE && no_abort_start) {
        rej = rule_cut_in(p, w, sc, tr);
    }
    ev->reject = (uint8_t)rej;
    ev->feasible = (uint8_t)(rej == CORMP_REJ_NONE);
}
