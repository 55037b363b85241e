/*
 * The one entry point: validation, the four phases, the cross-cycle state.
 * No heap, no clock, no I/O; the only state is in the caller's context.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"

static void ctx_reset(cormp_ctx_t *ctx, const cormp_params_t *p)
{
    memset(ctx, 0, sizeof *ctx);
    ctx->params = *p;
    if (p->profile == CORMP_PROFILE_CUSTOM || cormp_profile_rank(p->profile, ctx->params.rank) != CORMP_OK) {
        memcpy(ctx->params.rank, p->rank, sizeof ctx->params.rank);
    }
    if (cormp_roc_weights(ctx->params.rank, ctx->weights) != CORMP_OK) {
        memset(ctx->weights, 0, sizeof ctx->weights);
    }
    ctx->last_now_us = INT64_MIN;
    ctx->lat_mode = CORMP_LAT_KEEP;
    ctx->lc_target_lane_id = -1;
    ctx->lc_origin_lane_id = -1;
    ctx->last_maneuver = CORMP_M_KLS;
}

cormp_status_t cormp_init(cormp_ctx_t *ctx, const cormp_params_t *params)
{
    cormp_params_t def;
    cormp_status_t st;
    if (ctx == NULL) {
        return CORMP_ERR_NULL;
    }
    cormp_params_default(&def);
    st = params == NULL ? CORMP_ERR_NULL : cormp_params_validate(params, NULL);
    ctx_reset(ctx, st == CORMP_OK ? params : &def);
    return st;
}

cormp_status_t cormp_set_params(cormp_ctx_t *ctx, const cormp_params_t *params)
{
    cormp_status_t st;
    if (ctx == NULL || params == NULL) {
        return CORMP_ERR_NULL;
    }
    st = cormp_params_validate(params, NULL);
    if (st != CORMP_OK) {
        return st;
    }
    ctx->next_params = *params;
    ctx->pending_params = 1; /* takes effect at the start of the next cycle */
    return CORMP_OK;
}

static void apply_pending(cormp_ctx_t *ctx)
{
    if (!ctx->pending_params) {
        return;
    }
    ctx->params = ctx->next_params;
    if (ctx->params.profile != CORMP_PROFILE_CUSTOM) {
        if (cormp_profile_rank(ctx->params.profile, ctx->params.rank) != CORMP_OK) {
            cormp_params_default(&ctx->params);
        }
    }
    if (cormp_roc_weights(ctx->params.rank, ctx->weights) != CORMP_OK) {
        memset(ctx->weights, 0, sizeof ctx->weights);
    }
    ctx->pending_params = 0;
}

static int32_t status_of_reason(uint8_t reason)
{
    switch (reason) {
    case CORMP_FB_STALE_INPUT:
        return CORMP_ERR_STALE;
    case CORMP_FB_INVALID_INPUT:
        return CORMP_ERR_RANGE;
    default:
        return CORMP_OK;
    }
}

void cormp_fill_fallback(const cormp_ctx_t *ctx, uint8_t reason, int32_t status, cormp_output_t *out)
{
    int m;
    out->status = status;
    out->maneuver = CORMP_M_STOP;
    out->fallback = reason;
    out->lat_mode = ctx->lat_mode;
    out->target_lane_rel = 0;
    out->target_lane_id = -1;
    out->target_speed_mps = 0.0;
    out->accel_cmd_mps2 = ctx->params.a_min_mps2;
    out->margin = 0.0;
    out->runner_up = -1;
    out->profile = ctx->params.profile;
    memcpy(out->weights, ctx->weights, sizeof out->weights);
    if (reason != CORMP_FB_NONE_FEASIBLE) {
        for (m = 0; m < CORMP_N_MANEUVERS; m++) {
            cormp_eval_t *e = &out->eval[m];
            memset(e, 0, sizeof *e);
            e->reject = CORMP_REJ_INPUT;
            e->ttc_min_s = CORMP_FAR;
            e->min_gap_m = CORMP_FAR;
            memset(e->state, CORMP_S_LOSS, sizeof e->state);
        }
    }
}

void cormp_fallback(cormp_ctx_t *ctx, int64_t now_us, uint8_t reason, cormp_output_t *out)
{
    if (ctx == NULL) {
        return;
    }
    ctx->cycle++;
    if (!ctx->has_last || now_us > ctx->last_now_us) {
        ctx->last_now_us = now_us;
        ctx->has_last = 1;
    }
    if (reason == CORMP_FB_NONE || reason >= CORMP_FB_COUNT) {
        reason = CORMP_FB_STALE_INPUT;
    }
    ctx->last_maneuver = CORMP_M_STOP;
    if (out == NULL) {
        return;
    }
    memset(out, 0, sizeof *out);
    out->cycle = ctx->cycle;
    out->now_us = now_us;
    out->ap_lane_rel = 0;
    /* nothing was evaluated: every maneuver says so, whatever the reason */
    cormp_fill_fallback(ctx, CORMP_FB_INVALID_INPUT, status_of_reason(reason), out);
    out->fallback = reason;
}

/* Update the lane change bookkeeping from the new snapshot (lane ids). */
static void lateral_update(cormp_ctx_t *ctx, const cormp_world_t *w, int64_t now_us, cormp_lat_ctx_t *lat)
{
    const cormp_scene_t *sc = &ctx->scene;
    double off = -cormp_lane_y(&w->lane[sc->ego_lane], 0.0); /* ego minus its lane centre */
    int i, rel = 99;
    lat->committed = -1;
    if (ctx->lat_mode != CORMP_LAT_KEEP) {
        /* Commitment timeout: no lateral progress toward the lane driven to
         * (the target, or the origin when aborting) for lc_timeout_factor *
         * lc_duration_s: the ego is not following; the commitment expires. */
        int32_t goal = ctx->lat_mode == CORMP_LAT_CHANGING ? ctx->lc_target_lane_id : ctx->lc_origin_lane_id;
        double dist = 1e30;
        for (i = 0; i < (int)w->n_lane; i++) {
            if (w->lane[i].id == goal) {
                dist = fabs(cormp_lane_y(&w->lane[i], 0.0));
            }
        }
        if (dist < ctx->lc_best_dist_m - CORMP_LC_PROGRESS_M) {
            ctx->lc_best_dist_m = dist;
            ctx->lc_progress_us = now_us;
        } else if ((double)(now_us - ctx->lc_progress_us) >
                   ctx->params.lc_timeout_factor * ctx->params.lc_duration_s * 1e6) {
            ctx->lat_mode = CORMP_LAT_KEEP;
            ctx->lc_crossed = 0;
            ctx->last_lateral_us = now_us;
            ctx->has_lateral = 1;
            ctx->n_lc_expired++;
        } else {
            /* neither progress nor timeout: the watch goes on */
        }
    }
    if (ctx->lat_mode == CORMP_LAT_CHANGING) {
        for (i = 0; i < (int)w->n_lane; i++) {
            if (w->lane[i].id == ctx->lc_target_lane_id) {
                rel = w->lane[i].rel_index;
            }
        }
        if (rel == 0) {
            ctx->lc_crossed = 1;
            if (fabs(off) <= CORMP_CENTRE_TOL_M) {
                ctx->lat_mode = CORMP_LAT_KEEP; /* done */
                ctx->last_lateral_us = now_us;
                ctx->has_lateral = 1;
            } else {
                lat->committed = CORMP_M_KLS; /* centring: no lateral option */
            }
        } else if (rel == 1 && !ctx->lc_crossed) {
            lat->committed = CORMP_M_CLL;
        } else if (rel == -1 && !ctx->lc_crossed) {
            lat->committed = CORMP_M_CLR;
        } else {
            /* the target lane is gone or not adjacent any more: abort */
            ctx->lat_mode = CORMP_LAT_ABORTING;
            ctx->last_lateral_us = now_us;
            ctx->has_lateral = 1;
            cormp_lat_watch_start(ctx, w, now_us, ctx->lc_origin_lane_id);
            lat->committed = CORMP_M_KLS;
        }
    } else if (ctx->lat_mode == CORMP_LAT_ABORTING) {
        if (fabs(off) <= CORMP_CENTRE_TOL_M) {
            ctx->lat_mode = CORMP_LAT_KEEP;
            ctx->last_lateral_us = now_us;
            ctx->has_lateral = 1;
        } else {
            lat->committed = CORMP_M_KLS;
        }
    } else {
        /* CORMP_LAT_KEEP: nothing is held */
    }
    lat->t_lat_s = ctx->params.lc_duration_s;
    if (ctx->lat_mode == CORMP_LAT_CHANGING) {
        double left = ctx->params.lc_duration_s - (double)(now_us - ctx->lc_start_us) * 1e-6;
        lat->t_lat_s = cormp_max(left, ctx->params.lc_duration_s / 3.0);
    }
    lat->dwell_active = (uint8_t)(ctx->has_lateral &&
                                  (double)(now_us - ctx->last_lateral_us) < ctx->params.lc_dwell_s * 1e6);
}

/* Second line of defence behind validation: a maneuver with any number that
 * is not finite (V, a mu, a sample of its trajectory, a control point, its
 * figures) is infeasible, rejected NUMERIC, and everything published about
 * it is zeroed, so that no NaN or Inf is ever chosen or leaves the core. */
static int all_finite(const double *x, int n)
{
    int i;
    double z[4] = {0.0, 0.0, 0.0, 0.0};
    /* x * 0 is 0 for a finite x, NaN for NaN or Inf: no branch per element;
     * four independent sums (a NaN stays NaN in any of them), so that the
     * adds do not wait for each other */
    for (i = 0; i + 3 < n; i += 4) {
        z[0] += x[i] * 0.0;
        z[1] += x[i + 1] * 0.0;
        z[2] += x[i + 2] * 0.0;
        z[3] += x[i + 3] * 0.0;
    }
    for (; i < n; i++) {
        z[0] += x[i] * 0.0;
    }
    return (z[0] + z[1]) + (z[2] + z[3]) == 0.0;
}

void cormp_guard_numeric(const cormp_scene_t *sc, int m, cormp_eval_t *e)
{
    const cormp_traj_t *tr = &sc->traj[m];
    int n = (int)sc->n_samples;
    double fig[6];
    fig[0] = e->value;
    fig[1] = e->ttc_min_s;
    fig[2] = e->min_gap_m;
    fig[3] = e->target_speed_mps;
    fig[4] = e->accel_mps2;
    fig[5] = e->end_s_m;
    if (all_finite(fig, 6) && all_finite(e->mu, CORMP_N_RESOURCES) && all_finite(e->ctrl_x_m, CORMP_BEZIER_POINTS) &&
        all_finite(e->ctrl_y_m, CORMP_BEZIER_POINTS) &&
        (e->reject == CORMP_REJ_NO_LANE ||
         (all_finite(tr->s, n) && all_finite(tr->v, n) && all_finite(tr->a, n) && all_finite(tr->y, n)))) {
        return;
    }
    memset(e->mu, 0, sizeof e->mu);
    memset(e->state, CORMP_S_LOSS, sizeof e->state);
    memset(e->ctrl_x_m, 0, sizeof e->ctrl_x_m);
    memset(e->ctrl_y_m, 0, sizeof e->ctrl_y_m);
    e->feasible = 0;
    e->reject = CORMP_REJ_NUMERIC;
    e->value = 0.0;
    e->ttc_min_s = CORMP_FAR;
    e->min_gap_m = CORMP_FAR;
    e->target_speed_mps = 0.0;
    e->accel_mps2 = 0.0;
    e->end_s_m = 0.0;
}

cormp_status_t cormp_step(cormp_ctx_t *ctx, const cormp_world_t *world, int64_t now_us, cormp_output_t *out)
{
    cormp_status_t st;
    cormp_lat_ctx_t lat;
    int m;
    if (ctx == NULL || out == NULL) {
        return CORMP_ERR_NULL;
    }
    memset(out, 0, sizeof *out);
    apply_pending(ctx);
    ctx->cycle++;
    out->cycle = ctx->cycle;
    out->now_us = now_us;
    out->profile = ctx->params.profile;
    memcpy(out->weights, ctx->weights, sizeof out->weights);

    if (ctx->has_last && now_us <= ctx->last_now_us) {
        st = CORMP_ERR_TIME;
    } else {
        st = cormp_world_check(world);
        ctx->last_now_us = now_us;
        ctx->has_last = 1;
    }
    if (world != NULL) {
        out->world_utime_us = world->utime_us;
    } else if (st == CORMP_OK) {
        st = CORMP_ERR_NULL; /* not reached: the world check refuses NULL */
    } else {
        /* st already says why (time, or the world check's NULL) */
    }
    if (st != CORMP_OK || world == NULL) {
        cormp_fill_fallback(ctx, CORMP_FB_INVALID_INPUT, st, out);
        ctx->last_maneuver = CORMP_M_STOP;
        return st;
    }

    cormp_recognise(&ctx->params, world, &ctx->scene);
    out->n_interacting = ctx->scene.n_pred;
    out->ap_lane_rel = world->lane[ctx->scene.ap_lane].rel_index;
    lateral_update(ctx, world, now_us, &lat);
    for (m = 0; m < CORMP_N_MANEUVERS; m++) {
        cormp_identify(&ctx->params, world, &ctx->scene, m, &lat, out->eval);
        cormp_evaluate(&ctx->params, world, &ctx->scene, m, ctx->weights, &out->eval[m]);
        cormp_guard_numeric(&ctx->scene, m, &out->eval[m]);
    }
    out->status = CORMP_OK;
    cormp_decide(ctx, world, now_us, out);
    out->lat_mode = ctx->lat_mode;
    ctx->last_maneuver = out->maneuver;
    return CORMP_OK;
}
