/*
 * Phase 1, scenario recognition (paper, "Methodology"): select the objects
 * that interact with the ego within the horizon, predict each with a cubic
 * Bezier curve at constant velocity, flag blocked lanes and occupied
 * crosswalks, and derive the a-priori lane L_ap.
 *
 * Selection. An object is kept when
 *   - exist_prob >= min_exist_prob;
 *   - it is inside the longitudinal window that the horizon can reach:
 *       x >= -(crowd_behind_m + max(0, vx - v_ego) * T)      (behind, closing in)
 *       x <=  v_max * T + crowd_ahead_m + max(0, -vx) * T    (ahead, v_max = max(v_ego, lane limits))
 *     the crowdedness windows double as the recognition margins, so that every
 *     object the crowdedness resource counts is also predicted;
 *   - its predicted lateral sweep comes within safe_lat_m of the corridor made
 *     of the ego lane and the lanes at rel -1 and +1 (the lanes the ego can
 *     reach). Pedestrians and bicycles walking toward the corridor (or a
 *     crosswalk on it) are kept by the same sweep test.
 *
 * Prediction. T = horizon, D = vx * T. Control points are equally spaced in x
 * (x0, x0 + D/3, x0 + 2D/3, x0 + D), so x(u) = x0 + D u and u = t / T is the
 * time parameter at constant velocity.
 *   (vy_rel = vy - vx yc'(x0) is the lateral speed relative to the lane's direction)
 *   - in a lane, |vy_rel| <= CORMP_LAT_TURN_MPS: follow the lane centre, keeping the
 *     lateral offset d = y0 - yc(x0): P0y = y0, P1y = y0 + yc'(x0) D/3,
 *     P2y = P3y - yc'(x3) D/3, P3y = yc(x3) + d (Hermite end tangents);
 *   - in a lane, |vy_rel| > CORMP_LAT_TURN_MPS toward an existing neighbour lane:
 *     P3y = that lane's centre at x3 if vy_rel * T reaches it, else where
 *     following its lane plus vy_rel T takes it; P1y = y0 + vy T/3 (the
 *     velocity it has now; its part across the lane at most what reaches
 *     P3), P2y = P3y - yt'(x3) D/3 (the end tangent along that lane);
 *   - the same toward its own lane's centre when it is off it and moving
 *     back toward it (the end of a lane change, or a car that drifted and
 *     corrects), however near the centre: it is not held on its offset, which
 *     would keep it on the lane line, and not carried on into the next lane
 *     (the last half metre of a change still has a lateral speed above
 *     CORMP_LAT_TURN_MPS);
 *   - pedestrians, bicycles and objects in no lane: a straight line at (vx, vy).
 */
#include <math.h>
#include <string.h>

#include "internal.h"

int cormp_lane_at(const cormp_world_t *w, double x, double y)
{
    int i, best = -1;
    double best_d = 1e30;
    for (i = 0; i < (int)w->n_lane; i++) {
        const cormp_lane_t *l = &w->lane[i];
        double d;
        if (x > l->x_end_m) {
            continue; /* the lane has ended there */
        }
        d = fabs(y - cormp_lane_y(l, x));
        if (d <= 0.5 * l->width_m && d < best_d) {
            best_d = d;
            best = i;
        }
    }
    return best;
}

/* A lane "really ends" (a merge, the end of an entry lane) when another
 * lane goes on more than 10 m beyond its end; otherwise x_end_m is taken as
 * the end of what perception sees, not of the road. */
int cormp_lane_really_ends(const cormp_world_t *w, int lane)
{
    int i;
    for (i = 0; i < (int)w->n_lane; i++) {
        if (w->lane[i].x_end_m > w->lane[lane].x_end_m + 10.0) {
            return 1;
        }
    }
    return 0;
}

int cormp_lane_of_rel(const cormp_scene_t *sc, int rel)
{
    if (rel < -CORMP_MAX_LANES || rel > CORMP_MAX_LANES) {
        return -1;
    }
    return sc->lane_of_rel[rel + CORMP_MAX_LANES];
}

static int is_vru(uint8_t cls)
{
    return cls == CORMP_CLASS_PEDESTRIAN || cls == CORMP_CLASS_BICYCLE;
}

/* Crowdedness weight of a class: how much of a lane it takes. */
static double class_weight(uint8_t cls)
{
    switch (cls) {
    case CORMP_CLASS_TRUCK:
        return 2.0;
    case CORMP_CLASS_MOTORBIKE:
    case CORMP_CLASS_BICYCLE:
    case CORMP_CLASS_PEDESTRIAN:
        return 0.5;
    default:
        return 1.0;
    }
}

/* Predict object o into pr over n samples. */
static void predict(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc,
                    const cormp_object_t *o, int n, cormp_pred_t *pr)
{
    double T = (double)(n - 1) * p->dt_s;
    double D = o->vx_mps * T;
    double x3 = o->x_m + D;
    /* cos(0) = 1 and sin(0) = 0 exactly: most objects are aligned */
    double ch = o->heading_rad == 0.0 ? 1.0 : fabs(cos(o->heading_rad));
    double sh = o->heading_rad == 0.0 ? 0.0 : fabs(sin(o->heading_rad));
    int k, lane = is_vru(o->cls) ? -1 : cormp_lane_at(w, o->x_m, o->y_m);

    pr->cls = o->cls;
    pr->lane = (int8_t)lane;
    pr->hx = 0.5 * o->length_m * ch + 0.5 * o->width_m * sh;
    pr->hy = 0.5 * o->length_m * sh + 0.5 * o->width_m * ch;
    pr->hl = 0.5 * o->length_m;
    pr->hw = 0.5 * o->width_m;
    pr->cos_h = o->heading_rad == 0.0 ? 1.0 : cos(o->heading_rad);
    pr->sin_h = o->heading_rad == 0.0 ? 0.0 : sin(o->heading_rad);
    pr->unc0_m = p->sigma_k * o->pos_std_m;
    pr->vx = o->vx_mps;
    pr->vy = o->vy_mps;
    pr->weight = class_weight(o->cls) * o->exist_prob;
    pr->rss_rear_m = cormp_rss_rear(p, cormp_max(0.0, o->vx_mps));
    pr->rss_front_m = cormp_rss_front(p, cormp_max(0.0, o->vx_mps));
    /* hypot(vx, vy) >= max(|vx|, |vy|), less a rounding far below the
     * factor 2 here: no call when one component settles it */
    pr->stopped = (uint8_t)(fabs(o->vx_mps) < 2.0 * CORMP_STOPPED_MPS && fabs(o->vy_mps) < 2.0 * CORMP_STOPPED_MPS &&
                            hypot(o->vx_mps, o->vy_mps) < CORMP_STOPPED_MPS);
    for (k = 0; k < CORMP_BEZIER_POINTS; k++) {
        pr->ctrl_x[k] = o->x_m + D * (double)k / 3.0;
    }
    pr->ctrl_y[0] = o->y_m;
    if (lane < 0) {
        for (k = 1; k < CORMP_BEZIER_POINTS; k++) {
            pr->ctrl_y[k] = o->y_m + o->vy_mps * T * (double)k / 3.0;
        }
    } else {
        const cormp_lane_t *l = &w->lane[lane];
        int next = -1;
        /* lateral speed relative to the lane's direction: on a curve or with
         * the ego's heading off its lane, an object that follows its lane has
         * a ground vy of vx times the lane's slope, which is no lane change */
        double vy_rel = o->vy_mps - o->vx_mps * cormp_lane_dy(l, o->x_m);
        double off = o->y_m - cormp_lane_y(l, o->x_m);
        if (fabs(vy_rel) > CORMP_LAT_TURN_MPS) {
            if (vy_rel * off < 0.0) {
                /* moving back toward its own lane's centre: completing a
                 * change (or correcting a drift), however near the centre
                 * it is already; its heading settles there, it does not
                 * go on into the next lane */
                next = lane;
            } else {
                next = cormp_lane_of_rel(sc, (int)l->rel_index + (vy_rel > 0.0 ? 1 : -1));
            }
        }
        if (next >= 0) {
            double yt = cormp_lane_y(&w->lane[next], x3);
            double base = cormp_lane_y(l, x3) + off; /* where following its lane would take it */
            double drift = base + vy_rel * T;
            double y3 = (fabs(drift - base) >= fabs(yt - base)) ? yt : drift;
            /* P1 along its present velocity, P2 along the lane it ends in:
             * relative to the lanes, which slope in the ego frame when the
             * ego's heading is off them (with P2 = P3 and P1 compared in ego
             * axes, a lane slope of 0.2 bent the path a metre back toward
             * the lane it leaves) */
            double rel1 = vy_rel * T / 3.0, rel3 = y3 - base;
            if (rel1 * (rel1 - rel3) > 0.0) {
                rel1 = rel3; /* never overshoot the target lane */
            }
            pr->ctrl_y[1] = o->y_m + cormp_lane_dy(l, o->x_m) * D / 3.0 + rel1;
            pr->ctrl_y[2] = y3 - cormp_lane_dy(&w->lane[next], x3) * D / 3.0;
            pr->ctrl_y[3] = y3;
        } else {
            double d = o->y_m - cormp_lane_y(l, o->x_m);
            double y3 = cormp_lane_y(l, x3) + d;
            pr->ctrl_y[1] = o->y_m + cormp_lane_dy(l, o->x_m) * D / 3.0;
            pr->ctrl_y[2] = y3 - cormp_lane_dy(l, x3) * D / 3.0;
            pr->ctrl_y[3] = y3;
        }
    }
    {
        /* the Bezier in power form (Horner per sample) */
        const double *c = pr->ctrl_y;
        double a0 = c[0], a1 = 3.0 * (c[1] - c[0]), a2 = 3.0 * (c[0] - 2.0 * c[1] + c[2]);
        double a3 = c[3] - c[0] + 3.0 * (c[1] - c[2]);
        const double *us = sc->u; /* k / (n - 1) */
        double lo[2], hi[2];
        for (k = 0; k < n; k++) { /* no dependence between samples: vectorised */
            double u = us[k];
            pr->x[k] = o->x_m + D * u;
            pr->y[k] = a0 + u * (a1 + u * (a2 + u * a3));
        }
        /* bounds in two interleaved halves (even and odd samples: the two
         * lanes of a v2_t, independent, so they go in parallel); every use
         * adds or subtracts hy > 0 first, so which of -0 and +0 a bound of 0
         * comes out as makes no difference */
        {
            v2_t lo2 = v2_splat(o->y_m), hi2 = v2_splat(o->y_m);
            for (k = 0; k + 1 < n; k += 2) {
                v2_t y2 = v2_load(&pr->y[k]);
                lo2 = v2_min(lo2, y2);
                hi2 = v2_max(hi2, y2);
            }
            lo[0] = v2_first(lo2);
            lo[1] = v2_second(lo2);
            hi[0] = v2_first(hi2);
            hi[1] = v2_second(hi2);
        }
        if (k < n) {
            lo[0] = cormp_min(lo[0], pr->y[k]);
            hi[0] = cormp_max(hi[0], pr->y[k]);
        }
        pr->ymin = cormp_min(lo[0], lo[1]);
        pr->ymax = cormp_max(hi[0], hi[1]);
        pr->xmin = cormp_min(pr->x[0], pr->x[n - 1]);
        pr->xmax = cormp_max(pr->x[0], pr->x[n - 1]);
    }
    pr->lane_end = (int8_t)(is_vru(o->cls) ? -1 : cormp_lane_at(w, pr->x[n - 1], pr->y[n - 1]));
    pr->follower = (uint8_t)(o->x_m + pr->hx < -0.5 * w->ego.length_m &&
                             fabs(o->y_m) < pr->hy + 0.5 * w->ego.width_m);
}

/* A lane keep-right may choose: an unrestricted driving lane (l < 0: none). */
static int keep_right_lane(const cormp_world_t *w, int l)
{
    return l >= 0 && w->lane[l].type == CORMP_LANE_DRIVING && !w->lane[l].restricted;
}

int cormp_apriori_lane(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc)
{
    int rel, i;
    if (w->route.valid) {
        int l, ego_rel = (int)w->lane[sc->ego_lane].rel_index;
        if (w->route.ap_lane_rel > ego_rel + 1 || w->route.ap_lane_rel < ego_rel - 1) {
            /* More than one lane away (an exit three lanes over): one lane at
             * a time, the next one toward it is this cycle's a-priori lane.
             * Measured from the route's lane itself every lane before the
             * last would be ap_lanes_zero or more away, all scored 0, and
             * nothing would move toward it. */
            l = cormp_lane_of_rel(sc, ego_rel + (w->route.ap_lane_rel > ego_rel ? 1 : -1));
            if (l >= 0) {
                return l;
            }
        }
        l = cormp_lane_of_rel(sc, w->route.ap_lane_rel);
        if (l >= 0) {
            return l;
        }
        /* The route wants a lane we do not see: the nearest one toward it. */
        rel = w->route.ap_lane_rel;
        for (i = 0; i < 2 * CORMP_MAX_LANES && rel != 0; i++) {
            rel += rel > 0 ? -1 : 1;
            l = cormp_lane_of_rel(sc, rel);
            if (l >= 0) {
                return l;
            }
        }
        return sc->ego_lane;
    }
    if (p->ap_policy == CORMP_AP_CURRENT) {
        return sc->ego_lane;
    }
    /* Keep right except to pass: the rightmost unrestricted driving lane,
     * skipping lanes blocked by a stopped object ahead and lanes whose pace
     * is more than ap_pass_margin_mps below the best unblocked lane's
     * (passing is what the lanes to the left are for); if every such lane is
     * skipped, the rightmost unblocked one, then the rightmost one. */
    {
        int pass, best = -1;
        double top = 0.0;
        for (rel = -CORMP_MAX_LANES; rel <= CORMP_MAX_LANES; rel++) {
            int l = cormp_lane_of_rel(sc, rel);
            if (keep_right_lane(w, l) && !sc->blocked[l]) {
                top = cormp_max(top, sc->pace[l]);
            }
        }
        for (pass = 0; pass < 3 && best < 0; pass++) {
            for (rel = -CORMP_MAX_LANES; rel <= CORMP_MAX_LANES; rel++) {
                int l = cormp_lane_of_rel(sc, rel);
                if (!keep_right_lane(w, l)) {
                    continue;
                }
                if (pass < 2 && sc->blocked[l]) {
                    continue;
                }
                if (pass == 0 && sc->pace[l] < top - p->ap_pass_margin_mps) {
                    continue;
                }
                best = l;
                break;
            }
        }
        return best >= 0 ? best : sc->ego_lane;
    }
}

void cormp_recognise(const cormp_params_t *p, const cormp_world_t *w, cormp_scene_t *sc)
{
    int i, k, n;
    double T, v = w->ego.speed_mps, vmax = v;
    double hx_e = 0.5 * w->ego.length_m;
    int c_lo = -1, c_hi = -1;

    n = (int)floor(p->horizon_s / p->dt_s + 0.5) + 1;
    if (n > CORMP_MAX_SAMPLES) {
        n = CORMP_MAX_SAMPLES;
    }
    sc->n_samples = (uint16_t)n;
    sc->m0 = tan(cormp_clamp(w->ego.heading_rad, -1.0, 1.0));
    for (k = 0; k < n; k++) {
        sc->u[k] = (double)k * (1.0 / (double)(n - 1));
        sc->g_unc[k] = p->growth_mps * ((double)k * p->dt_s);
        sc->g_lat[k] = cormp_min(sc->g_unc[k], p->growth_lat_max_m);
    }
    sc->est_valid = 0;
    sc->kls_is_kla = 0;
    memset(sc->built, 0, sizeof sc->built);
    T = (double)(n - 1) * p->dt_s;
    memset(sc->lane_of_rel, -1, sizeof sc->lane_of_rel);
    memset(sc->blocked, 0, sizeof sc->blocked);
    for (i = 0; i < CORMP_MAX_LANES; i++) {
        sc->pace[i] = i < (int)w->n_lane ? w->lane[i].speed_limit_mps : 0.0;
    }
    memset(sc->cw_occupied, 0, sizeof sc->cw_occupied);
    sc->ego_lane = -1;
    for (i = 0; i < (int)w->n_lane; i++) {
        sc->lane_of_rel[w->lane[i].rel_index + CORMP_MAX_LANES] = (int8_t)i;
        if (w->lane[i].rel_index == 0) {
            sc->ego_lane = (int8_t)i;
        }
        vmax = cormp_max(vmax, w->lane[i].speed_limit_mps);
    }
    /* corridor: lanes rel -1..+1 that exist */
    c_lo = cormp_lane_of_rel(sc, -1) >= 0 ? cormp_lane_of_rel(sc, -1) : sc->ego_lane;
    c_hi = cormp_lane_of_rel(sc, 1) >= 0 ? cormp_lane_of_rel(sc, 1) : sc->ego_lane;

    sc->n_pred = 0;
    for (i = 0; i < (int)w->n_obj; i++) {
        const cormp_object_t *o = &w->obj[i];
        cormp_pred_t *pr;
        double lo, hi, ylo, yhi, xm;
        if (o->exist_prob < p->min_exist_prob) {
            continue;
        }
        lo = -(p->crowd_behind_m + cormp_max(0.0, o->vx_mps - v) * T);
        hi = vmax * T + p->crowd_ahead_m + cormp_max(0.0, -o->vx_mps) * T;
        if (o->x_m < lo || o->x_m > hi) {
            continue;
        }
        pr = &sc->pred[sc->n_pred];
        predict(p, w, sc, o, n, pr);
        pr->src = (uint16_t)i;
        /* blocked lanes: a stopped road user ahead (not a pedestrian) */
        if (!is_vru(o->cls) && pr->lane >= 0 && o->x_m > hx_e) {
            if (pr->stopped) {
                sc->blocked[pr->lane] = 1;
            }
            /* a lane's pace: a vehicle ahead that the ego catches up with */
            if (o->x_m - hx_e <= p->crowd_ahead_m + cormp_max(0.0, v - o->vx_mps) * T) {
                sc->pace[pr->lane] = cormp_min(sc->pace[pr->lane], cormp_max(0.0, o->vx_mps));
            }
        }
        /* lateral corridor at the object's mean x */
        xm = 0.5 * (pr->xmin + pr->xmax);
        ylo = cormp_lane_y(&w->lane[c_lo], xm) - 0.5 * w->lane[c_lo].width_m - p->safe_lat_m;
        yhi = cormp_lane_y(&w->lane[c_hi], xm) + 0.5 * w->lane[c_hi].width_m + p->safe_lat_m;
        if (pr->ymax + pr->hy < ylo || pr->ymin - pr->hy > yhi) {
            continue;
        }
        sc->n_pred++;
    }
    /* Crosswalk occupancy: a pedestrian or bicycle inside the inflated span
     * now or at any sample of its straight-line prediction. All VRUs count,
     * not only the selected ones. A VRU standing still (slower than
     * CORMP_STOPPED_MPS) counts only when it stands on the crossing (its
     * position inside the span itself): one waiting on the kerb for its own
     * signal is not on it, and taking it for one would hold the ego (even
     * inside a junction) for as long as it waits; once it walks off the kerb
     * its prediction enters the inflated span and the crossing is occupied. */
    for (k = 0; k < (int)w->n_crosswalk; k++) {
        const cormp_crosswalk_t *c = &w->crosswalk[k];
        for (i = 0; i < (int)w->n_obj && !sc->cw_occupied[k]; i++) {
            const cormp_object_t *o = &w->obj[i];
            int j;
            double m = CORMP_CW_INFLATE_M + 0.5 * cormp_max(o->length_m, o->width_m);
            if (!is_vru(o->cls) || o->exist_prob < p->min_exist_prob) {
                continue;
            }
            if (hypot(o->vx_mps, o->vy_mps) < CORMP_STOPPED_MPS) {
                m = 0.0; /* standing: on the crossing or not, where it stands */
            }
            for (j = 0; j < n; j++) {
                double t = (double)j * p->dt_s;
                double x = o->x_m + o->vx_mps * t, y = o->y_m + o->vy_mps * t;
                if (x >= c->x_near_m - m && x <= c->x_far_m + m && y >= c->y_right_m - m && y <= c->y_left_m + m) {
                    sc->cw_occupied[k] = 1;
                    break;
                }
            }
        }
    }
    sc->ap_lane = (int8_t)cormp_apriori_lane(p, w, sc);
}
