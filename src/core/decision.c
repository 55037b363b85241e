/*
 * Phase 4, decision (paper, eq. argmax): a* = argmax V over the feasible
 * maneuvers, with
 *   - a deterministic tie-break: profits within tie_eps are ties, resolved by
 *     the preference order KLS, KLA, KLD, CLR, CLL, STOP (least change first;
 *     right before left for the keep-right rule; STOP last);
 *   - hysteresis: a lane change starts only if it beats the best non-lateral
 *     maneuver by `hysteresis`;
 *   - lateral commitment across cycles, keyed by lane ids (relative indices
 *     shift when the ego crosses the line): once a change starts, the other
 *     lateral option is rejected COMMITTED and the change is held while it is
 *     feasible, until the ego is in the target lane within CORMP_CENTRE_TOL_M of
 *     its centre. If it becomes infeasible before the ego crosses, the planner
 *     aborts to the origin lane (the best feasible keep-lane maneuver, lat_mode
 *     ABORTING) and, when nothing is feasible, falls back. The dwell timer
 *     (lc_dwell_s) starts when a change completes or aborts. When the platform
 *     cannot abort a change it has begun (lc_abortable 0), no abort is
 *     planned: the change stays the decision, infeasible or not, with its own
 *     profile (which follows the target lane's traffic);
 *   - a commitment (change or abort) expires, back to KEEP with the dwell
 *     started, when the ego makes no lateral progress toward the lane it is
 *     driven to for lc_timeout_factor * lc_duration_s (step.c);
 *   - the emergency fallback when nothing is feasible: STOP with a_min braking,
 *     fallback = CORMP_FB_NONE_FEASIBLE, when the threat is ahead (or the
 *     keep-lane maneuvers fail another rule); when the threat of the least-bad
 *     keep-lane maneuver (see least_bad) is behind or beside, that maneuver at
 *     its own acceleration, fallback = CORMP_FB_LEAST_BAD.
 */
#include <string.h>

#include "internal.h"

const uint8_t cormp_tie_order[CORMP_N_MANEUVERS] = {CORMP_M_KLS, CORMP_M_KLA, CORMP_M_KLD,
                                                    CORMP_M_CLR, CORMP_M_CLL, CORMP_M_STOP};

static double lane_dist(const cormp_world_t *w, int32_t lane_id)
{
    int i;
    for (i = 0; i < (int)w->n_lane; i++) {
        if (w->lane[i].id == lane_id) {
            return cormp_abs(cormp_lane_y(&w->lane[i], 0.0)); /* the ego is at y = 0 */
        }
    }
    return 1e30;
}

void cormp_lat_watch_start(cormp_ctx_t *ctx, const cormp_world_t *w, int64_t now_us, int32_t lane_id)
{
    ctx->lc_best_dist_m = lane_dist(w, lane_id);
    ctx->lc_progress_us = now_us;
}

static int is_lateral(int m)
{
    return m == CORMP_M_CLL || m == CORMP_M_CLR;
}

/* Best feasible maneuver among those allowed by mask bit m; -1 if none. */
static int best_of(const cormp_output_t *out, double eps, unsigned mask)
{
    int i, best = -1;
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        int m = cormp_tie_order[i];
        if (!(mask & (1u << m)) || !out->eval[m].feasible) {
            continue;
        }
        if (best < 0 || out->eval[m].value > out->eval[best].value + eps) {
            best = m;
        }
    }
    return best;
}

/* Nothing feasible: the keep-lane maneuver rejected only by the object
 * rules (COLLISION or TTC) whose conflict is least bad: a TTC below the limit
 * is better than an overlap, a larger TTC better than a smaller, a later
 * overlap better than an earlier one; ties by the preference order. -1 if
 * every keep-lane maneuver failed an earlier rule. */
static int least_bad(const cormp_output_t *out, const cormp_scene_t *sc)
{
    int i, best = -1;
    double best_score = -1.0;
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        int m = cormp_tie_order[i];
        double score;
        if (is_lateral(m)) {
            continue;
        }
        if (out->eval[m].reject == CORMP_REJ_TTC) {
            score = 1000.0 + out->eval[m].ttc_min_s;
        } else if (out->eval[m].reject == CORMP_REJ_COLLISION) {
            score = (double)sc->traj[m].col_k;
        } else {
            continue;
        }
        if (score > best_score) {
            best_score = score;
            best = m;
        }
    }
    return best;
}

#define ALL_M 0x3Fu
#define KEEP_M ((1u << CORMP_M_KLA) | (1u << CORMP_M_KLS) | (1u << CORMP_M_KLD) | (1u << CORMP_M_STOP))

void cormp_decide(cormp_ctx_t *ctx, const cormp_world_t *w, int64_t now_us, cormp_output_t *out)
{
    const cormp_params_t *p = &ctx->params;
    const cormp_scene_t *sc = &ctx->scene;
    int chosen = -1, runner;
    int in_change = ctx->lat_mode == CORMP_LAT_CHANGING && !ctx->lc_crossed;

    if (in_change) {
        int mc = -1, i;
        for (i = 0; i < (int)w->n_lane; i++) {
            if (w->lane[i].id == ctx->lc_target_lane_id) {
                mc = w->lane[i].rel_index == 1 ? CORMP_M_CLL : (w->lane[i].rel_index == -1 ? CORMP_M_CLR : -1);
            }
        }
        if (mc >= 0 && (out->eval[mc].feasible || p->lc_abortable == 0.0)) {
            chosen = mc; /* held (when the platform cannot abort, also infeasible: it completes the change) */
        } else {
            chosen = best_of(out, p->tie_eps, KEEP_M);
            if (chosen >= 0) {
                ctx->lat_mode = CORMP_LAT_ABORTING; /* back to the origin lane */
                ctx->last_lateral_us = now_us;
                ctx->has_lateral = 1;
                cormp_lat_watch_start(ctx, w, now_us, ctx->lc_origin_lane_id);
            }
        }
    } else if (ctx->lat_mode != CORMP_LAT_KEEP) {
        chosen = best_of(out, p->tie_eps, KEEP_M); /* centring in the target, or aborting */
    } else {
        int best = best_of(out, p->tie_eps, ALL_M);
        int keep = best_of(out, p->tie_eps, KEEP_M);
        chosen = best;
        if (best >= 0 && is_lateral(best) && keep >= 0 &&
            out->eval[best].value < out->eval[keep].value + p->hysteresis) {
            chosen = keep;
        }
        if (chosen >= 0 && is_lateral(chosen)) {
            int t = cormp_lane_of_rel(sc, out->eval[chosen].target_lane_rel);
            ctx->lat_mode = CORMP_LAT_CHANGING;
            ctx->lc_target_lane_id = t >= 0 ? w->lane[t].id : -1;
            ctx->lc_origin_lane_id = w->lane[sc->ego_lane].id;
            ctx->lc_start_us = now_us;
            ctx->lc_crossed = 0;
            cormp_lat_watch_start(ctx, w, now_us, ctx->lc_target_lane_id);
        }
    }

    if (chosen < 0) {
        if (in_change) {
            ctx->lat_mode = CORMP_LAT_ABORTING;
            ctx->last_lateral_us = now_us;
            ctx->has_lateral = 1;
            cormp_lat_watch_start(ctx, w, now_us, ctx->lc_origin_lane_id);
        }
        int lb = least_bad(out, sc);
        cormp_fill_fallback(ctx, CORMP_FB_NONE_FEASIBLE, CORMP_OK, out);
        out->target_lane_id = w->lane[sc->ego_lane].id;
        if (lb >= 0 && !sc->traj[lb].threat_ahead) {
            /* the threat is behind or beside: braking hard does not avoid it
             * (and makes a rear-end collision worse); drive the least-bad
             * keep-lane maneuver, whose profile follows the traffic ahead */
            out->maneuver = (uint8_t)lb;
            out->fallback = CORMP_FB_LEAST_BAD;
            out->target_lane_rel = out->eval[lb].target_lane_rel;
            out->target_speed_mps = out->eval[lb].target_speed_mps;
            out->accel_cmd_mps2 = out->eval[lb].accel_mps2;
        }
        return;
    }

    /* runner-up: the best feasible other maneuver */
    runner = best_of(out, p->tie_eps, ALL_M & ~(1u << chosen));
    out->maneuver = (uint8_t)chosen;
    out->fallback = CORMP_FB_NONE;
    out->runner_up = (int8_t)runner;
    out->margin = runner >= 0 ? out->eval[chosen].value - out->eval[runner].value : 1.0;
    out->target_lane_rel = out->eval[chosen].target_lane_rel;
    {
        int t = cormp_lane_of_rel(sc, out->target_lane_rel);
        out->target_lane_id = t >= 0 ? w->lane[t].id : -1;
    }
    if (ctx->lat_mode == CORMP_LAT_CHANGING) {
        out->target_lane_id = ctx->lc_target_lane_id;
    }
    out->target_speed_mps = out->eval[chosen].target_speed_mps;
    out->accel_cmd_mps2 = out->eval[chosen].accel_mps2;
    out->lat_mode = ctx->lat_mode;
}
