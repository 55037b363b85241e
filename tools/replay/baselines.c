/*
 * Baseline planners: MOBIL + IDM, a CommonRoad SM1-style cost and a plain
 * utility planner. Formulas and parameters are documented in baselines.h.
 */
#include "baselines.h"

#include <math.h>
#include <stddef.h>

#include "driver.h"

#define PATH_SAMPLES 16 /* Bezier samples for the arc-length table */
#define TIME_SAMPLES 20 /* time steps over the horizon (0.2 s at 4 s) */
#define TIE_EPS 1e-9

void cormp_baseline_params_default(cormp_baseline_params_t *p)
{
    p->idm_a_mps2 = 1.0;
    p->idm_b_mps2 = 1.5;
    p->idm_T_s = 1.5;
    p->idm_s0_m = 2.0;
    p->idm_delta = 4.0;
    p->mobil_p = 0.25;
    p->mobil_a_th_mps2 = 0.2;
    p->mobil_b_safe_mps2 = 4.0;
    p->sm1_w_a = 50.0;
    p->sm1_w_sa = 50.0;
    p->sm1_w_sr = 50.0;
    p->sm1_w_l = 1.0;
    p->sm1_w_v = 20.0;
    p->sm1_w_o = 50.0;
    p->wheelbase_m = 2.7;
    p->u_w_safety = 0.4;
    p->u_w_time = 0.3;
    p->u_w_comfort = 0.2;
    p->u_w_apriori = 0.1;
    p->u_ttc_ref_s = 6.0;
}

const char *cormp_baseline_str(int b)
{
    static const char *const names[CORMP_N_BASELINES] = {"mobil", "sm1", "utility"};
    return b >= 0 && b < CORMP_N_BASELINES ? names[b] : "unknown";
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* IDM's free-road term (v / v0)^delta: its one pow(), the same for every
 * vehicle at one speed in one lane, so MOBIL computes it once for each. */
static double idm_free(const cormp_baseline_params_t *p, double v, double v0)
{
    double vv = v > 0.0 ? v : 0.0;
    return v0 > 0.1 ? pow(vv / v0, p->idm_delta) : 1.0;
}

/* IDM with the free-road term of (v, v0) given. */
static double idm_accel_free(const cormp_baseline_params_t *p, double free_term, double v, int has_lead,
                             double v_lead, double s)
{
    double vv = v > 0.0 ? v : 0.0;
    double inter = 0.0;
    if (has_lead) {
        double dv = vv - v_lead;
        double s_star = p->idm_s0_m + vv * p->idm_T_s + vv * dv / (2.0 * sqrt(p->idm_a_mps2 * p->idm_b_mps2));
        if (s_star < p->idm_s0_m) {
            s_star = p->idm_s0_m;
        }
        double ss = s > 0.1 ? s : 0.1;
        inter = (s_star / ss) * (s_star / ss);
    }
    return p->idm_a_mps2 * (1.0 - free_term - inter);
}

double cormp_idm_accel(const cormp_baseline_params_t *p, double v, double v0, int has_lead, double v_lead,
                       double s)
{
    return idm_accel_free(p, idm_free(p, v, v0), v, has_lead, v_lead, s);
}

static const cormp_lane_t *lane_at(const cormp_world_t *w, int rel)
{
    uint16_t n = w->n_lane <= CORMP_MAX_LANES ? w->n_lane : CORMP_MAX_LANES;
    for (uint16_t i = 0; i < n; i++) {
        if (w->lane[i].rel_index == rel) {
            return &w->lane[i];
        }
    }
    return NULL;
}

static double lane_y(const cormp_lane_t *l, double x)
{
    return l->c[0] + x * (l->c[1] + x * (l->c[2] + x * l->c[3]));
}

/* atan(+-0) is +-0: a straight lane or path skips the call, same result. */
static double atan_or_zero(double q)
{
    return q != 0.0 ? atan(q) : q;
}

static double lane_heading(const cormp_lane_t *l, double x)
{
    return atan_or_zero(l->c[1] + x * (2.0 * l->c[2] + x * 3.0 * l->c[3]));
}

/* A lane whose heading is +-0 everywhere (only c0 set): its J_O share is
 * zero, and a zero of either sign gives the same squared difference. Its
 * y(x) is c0 + (+-0): c0 itself but for the sign of a zero, which a
 * distance's fabs() does not see. */
static int lane_straight(const cormp_lane_t *l)
{
    return l->c[1] == 0.0 && l->c[2] == 0.0 && l->c[3] == 0.0;
}

/* Nearest vehicle ahead of and behind the ego in one lane (ego frame). */
typedef struct {
    int has_lead, has_follow;
    double lead_rear_x, lead_v;     /* x of the leader's rear bumper */
    double follow_front_x, follow_v; /* x of the follower's front bumper */
} lane_nb_t;

static void neighbours(const cormp_world_t *w, const cormp_params_t *cp, const cormp_lane_t *l, lane_nb_t *nb)
{
    nb->has_lead = 0;
    nb->has_follow = 0;
    nb->lead_rear_x = 0.0;
    nb->lead_v = 0.0;
    nb->follow_front_x = 0.0;
    nb->follow_v = 0.0;
    uint16_t n = w->n_obj <= CORMP_MAX_OBJECTS ? w->n_obj : CORMP_MAX_OBJECTS;
    int straight = lane_straight(l);
    for (uint16_t i = 0; i < n; i++) {
        const cormp_object_t *o = &w->obj[i];
        if (o->exist_prob < cp->min_exist_prob) {
            continue;
        }
        double y_lane = straight ? l->c[0] : lane_y(l, o->x_m);
        if (fabs(o->y_m - y_lane) > 0.5 * l->width_m) {
            continue;
        }
        if (o->x_m >= 0.0) {
            double rear = o->x_m - 0.5 * o->length_m;
            if (!nb->has_lead || rear < nb->lead_rear_x) {
                nb->has_lead = 1;
                nb->lead_rear_x = rear;
                nb->lead_v = o->vx_mps;
            }
        } else {
            double front = o->x_m + 0.5 * o->length_m;
            if (!nb->has_follow || front > nb->follow_front_x) {
                nb->has_follow = 1;
                nb->follow_front_x = front;
                nb->follow_v = o->vx_mps;
            }
        }
    }
}

/* What MOBIL needs of the ego's own lane, the same for both candidates. */
typedef struct {
    const cormp_lane_t *l0;
    lane_nb_t n0;
    double a_keep;    /* the ego's IDM acceleration if it stays */
    double free_ego;  /* its free-road term in lane 0 */
    double d_o;       /* the old follower's gain if the ego leaves (0 without one) */
} mobil_own_t;

/* MOBIL incentive of changing from lane 0 to lane rel; returns 0 and sets
 * *incentive if the change is safe, -1 if it is not (or the lane is missing). */
static int mobil_incentive(const cormp_baseline_params_t *bp, const cormp_params_t *cp, const cormp_world_t *w,
                           const mobil_own_t *own, int rel, double *incentive, double *a_new)
{
    const cormp_lane_t *lt = lane_at(w, rel);
    if (lt == NULL) {
        return -1;
    }
    lane_nb_t nt;
    neighbours(w, cp, lt, &nt);
    double v = w->ego.speed_mps;
    double half = 0.5 * w->ego.length_m;
    double a_c = own->a_keep;
    /* equal desired speeds give the same pow() */
    double free_t =
        lt->speed_limit_mps == own->l0->speed_limit_mps ? own->free_ego : idm_free(bp, v, lt->speed_limit_mps);
    double at_c = idm_accel_free(bp, free_t, v, nt.has_lead, nt.lead_v, nt.lead_rear_x - half);
    /* Physical room in the target lane. */
    if ((nt.has_lead && nt.lead_rear_x - half <= 0.0) || (nt.has_follow && -half - nt.follow_front_x <= 0.0)) {
        return -1;
    }
    double d_n = 0.0;
    if (nt.has_follow) {
        double vn = nt.follow_v;
        double free_n = idm_free(bp, vn, lt->speed_limit_mps);
        double a_n = idm_accel_free(bp, free_n, vn, nt.has_lead, nt.lead_v, nt.lead_rear_x - nt.follow_front_x);
        double at_n = idm_accel_free(bp, free_n, vn, 1, v, -half - nt.follow_front_x);
        if (at_n < -bp->mobil_b_safe_mps2) {
            return -1;
        }
        d_n = at_n - a_n;
    }
    *incentive = at_c - a_c + bp->mobil_p * (d_n + own->d_o);
    *a_new = at_c;
    return 0;
}

static void fallback_decision(const cormp_output_t *out, cormp_baseline_decision_t *d)
{
    d->lat = CORMP_LAT_NLC;
    d->maneuver = -1;
    d->target_speed_mps = out->target_speed_mps;
    d->accel_mps2 = out->accel_cmd_mps2;
    d->score = 0.0;
}

static void run_mobil(const cormp_baseline_params_t *bp, const cormp_params_t *cp, const cormp_world_t *w,
                      const cormp_output_t *out, cormp_baseline_decision_t *d)
{
    mobil_own_t own;
    own.l0 = lane_at(w, 0);
    if (own.l0 == NULL) {
        fallback_decision(out, d);
        return;
    }
    const cormp_lane_t *l0 = own.l0;
    double v = w->ego.speed_mps;
    double half = 0.5 * w->ego.length_m;
    neighbours(w, cp, l0, &own.n0);
    own.free_ego = idm_free(bp, v, l0->speed_limit_mps);
    own.a_keep = idm_accel_free(bp, own.free_ego, v, own.n0.has_lead, own.n0.lead_v, own.n0.lead_rear_x - half);
    own.d_o = 0.0;
    if (own.n0.has_follow && (out->eval[CORMP_M_CLL].feasible || out->eval[CORMP_M_CLR].feasible)) {
        double vo = own.n0.follow_v;
        double free_o = idm_free(bp, vo, l0->speed_limit_mps);
        double a_o = idm_accel_free(bp, free_o, vo, 1, v, -half - own.n0.follow_front_x);
        double at_o = idm_accel_free(bp, free_o, vo, own.n0.has_lead, own.n0.lead_v,
                                     own.n0.lead_rear_x - own.n0.follow_front_x);
        own.d_o = at_o - a_o;
    }
    double best = bp->mobil_a_th_mps2;
    int best_m = -1;
    double a_cmd = own.a_keep;
    double v0 = l0->speed_limit_mps;
    static const int cand[2] = {CORMP_M_CLL, CORMP_M_CLR};
    for (int k = 0; k < 2; k++) {
        int m = cand[k];
        if (!out->eval[m].feasible) {
            continue;
        }
        double inc = 0.0, a_new = 0.0;
        int rel = m == CORMP_M_CLL ? 1 : -1;
        if (mobil_incentive(bp, cp, w, &own, rel, &inc, &a_new) < 0) {
            continue;
        }
        if (inc > best + TIE_EPS) {
            best = inc;
            best_m = m;
            a_cmd = a_new;
            v0 = lane_at(w, rel)->speed_limit_mps;
        }
    }
    d->lat = best_m == CORMP_M_CLL ? CORMP_LAT_CLL : (best_m == CORMP_M_CLR ? CORMP_LAT_CLR : CORMP_LAT_NLC);
    d->maneuver = (int8_t)(best_m >= 0 ? best_m : CORMP_M_KLS);
    d->score = best_m >= 0 ? best : 0.0;
    d->accel_mps2 = clampd(a_cmd, cp->a_min_mps2, cp->a_max_mps2);
    double vmax = v > v0 ? v : v0;
    d->target_speed_mps = clampd(v + d->accel_mps2 * cp->horizon_s, 0.0, vmax);
}

/* A cubic Bezier in power form, p(u) = c0 + u (c1 + u (c2 + u c3)), set
 * once per trajectory: a point with its first and second derivative is then
 * 3 + 2 + 1 multiply-adds per axis instead of the Bernstein sums. */
typedef struct {
    double cx[4], cy[4];
} cubic_t;

static void cubic_of(const double *px, const double *py, cubic_t *c)
{
    c->cx[0] = px[0];
    c->cx[1] = 3.0 * (px[1] - px[0]);
    c->cx[2] = 3.0 * (px[2] - 2.0 * px[1] + px[0]);
    c->cx[3] = px[3] - 3.0 * px[2] + 3.0 * px[1] - px[0];
    c->cy[0] = py[0];
    c->cy[1] = 3.0 * (py[1] - py[0]);
    c->cy[2] = 3.0 * (py[2] - 2.0 * py[1] + py[0]);
    c->cy[3] = py[3] - 3.0 * py[2] + 3.0 * py[1] - py[0];
}

static double poly3(const double *c, double u)
{
    return c[0] + u * (c[1] + u * (c[2] + u * c[3]));
}

/* Point, first and second derivative at u. */
static void cubic_eval(const cubic_t *c, double u, double *x, double *y, double *dx, double *dy, double *ddx,
                       double *ddy)
{
    *x = poly3(c->cx, u);
    *y = poly3(c->cy, u);
    *dx = c->cx[1] + u * (2.0 * c->cx[2] + u * 3.0 * c->cx[3]);
    *dy = c->cy[1] + u * (2.0 * c->cy[2] + u * 3.0 * c->cy[3]);
    *ddx = 2.0 * c->cx[2] + u * 6.0 * c->cx[3];
    *ddy = 2.0 * c->cy[2] + u * 6.0 * c->cy[3];
}

typedef struct {
    double j_a, j_sa, j_sr, j_l, j_v, j_o;
    double a_lat_max;
} traj_terms_t;

/* The path keeps its y (the lateral coefficients are +-0, so y' and y''
 * are +-0 at every u) and moves forward at every u: x' = c1 + u (2 c2 +
 * 3 u c3) with |2 c2| + |3 c3| at most half of c1 > 0 stays positive
 * whatever the rounding. Its curvature is then +-0 and its heading +-0 (the
 * atan2 shortcut) at every sample: the steering terms, the lateral
 * acceleration and the path's share of J_O are zero. A keep-lane path of a
 * centred ego is one (its control points are 0, D/3, 2D/3, D along x). */
static int path_straight_ahead(const cubic_t *c)
{
    return c->cy[1] == 0.0 && c->cy[2] == 0.0 && c->cy[3] == 0.0 && c->cx[1] > 0.0 &&
           2.0 * fabs(c->cx[2]) + 3.0 * fabs(c->cx[3]) <= 0.5 * c->cx[1];
}

/* The speed profile at time tt: v0 + a tt kept within [v0, target] (and
 * >= 0), the acceleration 0 once the speed is held. */
static void speed_sample(const cormp_eval_t *e, double v0, double vlo, double vhi, double tt, double *v_out,
                         double *a_out)
{
    double v = v0 + e->accel_mps2 * tt;
    double a = e->accel_mps2;
    if (v <= vlo || v >= vhi) {
        v = clampd(v, vlo, vhi);
        a = tt > 0.0 ? 0.0 : a;
    }
    if (v < 0.0) {
        v = 0.0;
    }
    *v_out = v;
    *a_out = a;
}

/* Sample k of the speed profile: its speed, the trapezoid weight in *w_int,
 * and its acceleration and speed-offset terms added to *j_a and *j_v (the
 * same for a path with and without geometry). */
static inline double speed_terms(const cormp_eval_t *e, double v0, double vlo, double vhi, double vlim, int k,
                                 double dt, double *w_int, double *j_a, double *j_v)
{
    double v, a;
    speed_sample(e, v0, vlo, vhi, k * dt, &v, &a);
    *w_int = (k == 0 || k == TIME_SAMPLES) ? 0.5 * dt : dt; /* trapezoid */
    *j_a += a * a * *w_int;
    *j_v += (v - vlim) * (v - vlim) * *w_int;
    return v;
}

/* Integrate the SM1 terms along one maneuver's path and speed profile. */
static void traj_terms(const cormp_baseline_params_t *bp, const cormp_params_t *cp, const cormp_world_t *w,
                       const cormp_eval_t *e, traj_terms_t *t)
{
    double s_tab[PATH_SAMPLES + 1]; /* arc length at u = k / PATH_SAMPLES; filled where it is read */
    double x, y, dx, dy, ddx, ddy, px, py;
    cubic_t cb;
    cubic_of(e->ctrl_x_m, e->ctrl_y_m, &cb);
    const cormp_lane_t *lt = lane_at(w, e->target_lane_rel);
    if (lt == NULL) {
        lt = lane_at(w, 0);
    }
    int straight = path_straight_ahead(&cb);
    int lane_curved = lt != NULL && !lane_straight(lt);
    /* A straight path along a straight lane contributes nothing but its
     * speed profile: no arc-length table, no point on the path (the
     * speed-only loop below). */
    double path_len = 0.0;
    if (!straight || lane_curved) {
        s_tab[0] = 0.0;
        px = poly3(cb.cx, 0.0);
        py = poly3(cb.cy, 0.0);
        for (int k = 1; k <= PATH_SAMPLES; k++) {
            double u = (double)k / PATH_SAMPLES;
            x = poly3(cb.cx, u);
            y = poly3(cb.cy, u);
            /* metres: no overflow for hypot() to guard against */
            s_tab[k] = s_tab[k - 1] + sqrt((x - px) * (x - px) + (y - py) * (y - py));
            px = x;
            py = y;
        }
        path_len = s_tab[PATH_SAMPLES];
    }
    double vlim = lt != NULL ? lt->speed_limit_mps : 0.0;
    double v0 = w->ego.speed_mps;
    double vt = e->target_speed_mps;
    double vlo = v0 < vt ? v0 : vt, vhi = v0 < vt ? vt : v0;
    double dt = cp->horizon_s / TIME_SAMPLES;
    double s = 0.0, delta_prev = 0.0;
    int seg = 0;
    /* Sums in locals: a store through t may alias the doubles read through e,
     * w and bp, which then had to be read again. Same order of additions. */
    double j_a = 0.0, j_sa = 0.0, j_sr = 0.0, j_v = 0.0, j_o = 0.0, a_lat_max = 0.0;
    if (straight && !lane_curved) {
        /* A straight path along a straight lane: the steering, heading and
         * lateral terms would be sums of exact zeros, they stay 0, and the
         * speed profile has a loop of its own (lighter than the one below). */
        for (int k = 0; k <= TIME_SAMPLES; k++) {
            double w_int, v = speed_terms(e, v0, vlo, vhi, vlim, k, dt, &w_int, &j_a, &j_v);
            s += v * dt;
        }
    } else {
        for (int k = 0; k <= TIME_SAMPLES; k++) {
            double w_int, v = speed_terms(e, v0, vlo, vhi, vlim, k, dt, &w_int, &j_a, &j_v);
            double kappa = 0.0, heading = 0.0, xx = s;
            if (path_len > 1e-6) {
                while (seg < PATH_SAMPLES - 1 && s_tab[seg + 1] < s) {
                    seg++;
                }
                double u = 1.0;
                if (s < path_len) {
                    double ds = s_tab[seg + 1] - s_tab[seg];
                    double f = ds > 1e-12 ? (s - s_tab[seg]) / ds : 0.0;
                    double u0 = (double)seg / PATH_SAMPLES, u1 = (double)(seg + 1) / PATH_SAMPLES;
                    u = u0 + f * (u1 - u0);
                }
                if (straight) {
                    x = poly3(cb.cx, u); /* only where it is, for the lane's heading there */
                } else {
                    cubic_eval(&cb, u, &x, &y, &dx, &dy, &ddx, &ddy);
                    double sp2 = dx * dx + dy * dy;
                    if (sp2 > 1e-12) {
                        kappa = s < path_len ? (dx * ddy - dy * ddx) / (sp2 * sqrt(sp2)) : 0.0;
                        heading = dy == 0.0 && dx > 0.0 ? dy : atan2(dy, dx); /* atan2(+-0, x > 0) is +-0 */
                    }
                }
                xx = x + (s > path_len ? s - path_len : 0.0);
            }
            double delta = atan_or_zero(bp->wheelbase_m * kappa);
            double lane_h = lane_curved ? lane_heading(lt, xx) : 0.0;
            j_sa += delta * delta * w_int;
            if (k > 0) {
                double rate = (delta - delta_prev) / dt;
                j_sr += rate * rate * dt;
            }
            j_o += (heading - lane_h) * (heading - lane_h) * w_int;
            double alat = fabs(v * v * kappa);
            if (alat > a_lat_max) {
                a_lat_max = alat;
            }
            delta_prev = delta;
            s += v * dt;
        }
    }
    t->j_a = j_a;
    t->j_sa = j_sa;
    t->j_sr = j_sr;
    t->j_v = j_v;
    t->j_o = j_o;
    t->a_lat_max = a_lat_max;
    t->j_l = e->end_s_m > 0.0 ? e->end_s_m : s;
}

/* Equal values (a -0 against a +0 gives the same terms: they enter them
 * squared or added to a nonzero speed; the outputs are finite). */
static int same_values(const double *a, const double *b, int n)
{
    for (int i = 0; i < n; i++) {
        if (a[i] != b[i]) {
            return 0;
        }
    }
    return 1;
}

/* Two maneuvers with the same path and speed profile (KLS is often KLA's
 * trajectory, STOP KLD's) have the same SM1 terms. */
static int same_terms_input(const cormp_eval_t *a, const cormp_eval_t *b)
{
    return a->target_lane_rel == b->target_lane_rel && same_values(a->ctrl_x_m, b->ctrl_x_m, CORMP_BEZIER_POINTS) &&
           same_values(a->ctrl_y_m, b->ctrl_y_m, CORMP_BEZIER_POINTS) && a->accel_mps2 == b->accel_mps2 &&
           a->target_speed_mps == b->target_speed_mps && a->end_s_m == b->end_s_m;
}

/* The order in which ties are broken: no lateral move first. */
static const int tie_order[CORMP_N_MANEUVERS] = {CORMP_M_KLS, CORMP_M_KLA, CORMP_M_KLD,
                                                 CORMP_M_CLL, CORMP_M_CLR, CORMP_M_STOP};

static void set_choice(const cormp_output_t *out, int m, double score, cormp_baseline_decision_t *d)
{
    if (m < 0) {
        fallback_decision(out, d);
        return;
    }
    d->maneuver = (int8_t)m;
    d->lat = m == CORMP_M_CLL ? CORMP_LAT_CLL : (m == CORMP_M_CLR ? CORMP_LAT_CLR : CORMP_LAT_NLC);
    d->target_speed_mps = out->eval[m].target_speed_mps;
    d->accel_mps2 = out->eval[m].accel_mps2;
    d->score = score;
}

void cormp_baselines_run(const cormp_baseline_params_t *bp, const cormp_params_t *cp, const cormp_world_t *w,
                         const cormp_output_t *out, int valid, cormp_baseline_decision_t dec[CORMP_N_BASELINES])
{
    if (!valid || out->fallback != CORMP_FB_NONE) {
        for (int b = 0; b < CORMP_N_BASELINES; b++) {
            fallback_decision(out, &dec[b]);
        }
        return;
    }
    run_mobil(bp, cp, w, out, &dec[CORMP_BL_MOBIL]);

    int best_sm1 = -1, best_u = -1;
    double best_cost = 0.0, best_util = 0.0;
    double v = w->ego.speed_mps;
    traj_terms_t terms[CORMP_N_MANEUVERS];
    for (int k = 0; k < CORMP_N_MANEUVERS; k++) {
        int m = tie_order[k];
        const cormp_eval_t *e = &out->eval[m];
        if (!e->feasible) {
            continue;
        }
        int q = 0;
        while (q < k && !(out->eval[tie_order[q]].feasible && same_terms_input(&out->eval[tie_order[q]], e))) {
            q++;
        }
        if (q < k) {
            terms[k] = terms[q];
        } else {
            traj_terms(bp, cp, w, e, &terms[k]);
        }
        const traj_terms_t t = terms[k];
        double cost = bp->sm1_w_a * t.j_a + bp->sm1_w_sa * t.j_sa + bp->sm1_w_sr * t.j_sr + bp->sm1_w_l * t.j_l +
                      bp->sm1_w_v * t.j_v + bp->sm1_w_o * t.j_o;
        if (best_sm1 < 0 || cost < best_cost - TIE_EPS) {
            best_sm1 = m;
            best_cost = cost;
        }
        const cormp_lane_t *lt = lane_at(w, e->target_lane_rel);
        double vlim = lt != NULL ? lt->speed_limit_mps : (lane_at(w, 0) ? lane_at(w, 0)->speed_limit_mps : 1.0);
        double gap_ref = bp->idm_s0_m + v * bp->idm_T_s;
        double safety = clampd(e->ttc_min_s / bp->u_ttc_ref_s, 0.0, 1.0) * clampd(e->min_gap_m / gap_ref, 0.0, 1.0);
        double time_u = vlim > 0.0 ? clampd(t.j_l / (vlim * cp->horizon_s), 0.0, 1.0) : 0.0;
        double comfort = 1.0 - 0.5 * clampd(fabs(e->accel_mps2) / 3.5, 0.0, 1.0) -
                         0.5 * clampd(t.a_lat_max / 2.0, 0.0, 1.0);
        double apri = 1.0 - clampd(fabs((double)(e->target_lane_rel - out->ap_lane_rel)) / 2.0, 0.0, 1.0);
        double util = bp->u_w_safety * safety + bp->u_w_time * time_u + bp->u_w_comfort * comfort +
                      bp->u_w_apriori * apri;
        if (best_u < 0 || util > best_util + TIE_EPS) {
            best_u = m;
            best_util = util;
        }
    }
    set_choice(out, best_sm1, best_cost, &dec[CORMP_BL_SM1]);
    set_choice(out, best_u, best_util, &dec[CORMP_BL_UTILITY]);
}
