/*
 * Fuzz the planner with arbitrary decoded worlds: the input is read field by
 * field into a cormp_world_t (counts, enums, every double), then cormp_step()
 * runs several cycles on it with times taken from the input (including
 * steps that do not advance), moving the scene a little each cycle.
 *
 * A double is two bytes: most values map linearly onto a wide range around
 * the field's usual span, the top codes give the hostile ones (NaN, +-Inf,
 * +-DBL_MAX, denormals, -0, 1e300). Counts are one byte, so they also go
 * over capacity; enums one byte, so they also leave their range.
 *
 * Checked besides memory safety and UB: the output contract after every
 * step (harness.c), and determinism: a second context fed the same inputs
 * produces the same output bytes.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "cormp/cormp.h"
#include "harness.h"

typedef struct {
    const uint8_t *p;
    size_t n, pos;
} rd_t;

static unsigned u8(rd_t *r)
{
    return r->pos < r->n ? r->p[r->pos++] : 0u;
}

static unsigned u16(rd_t *r)
{
    unsigned hi = u8(r);
    return (hi << 8) | u8(r);
}

/* A double in [lo, hi] mostly, hostile values for the top 16 codes. */
static double dbl(rd_t *r, double lo, double hi)
{
    static const double special[16] = {
        (double)NAN, (double)INFINITY, -(double)INFINITY, DBL_MAX, -DBL_MAX, DBL_MIN, -DBL_MIN, 4.9e-324,
        -0.0, 0.0, 1e300, -1e300, 1e-300, 1e9, -1e9, 0.5,
    };
    unsigned v = u16(r);
    if (v >= 0xFFF0u) {
        return special[v - 0xFFF0u];
    }
    return lo + (hi - lo) * ((double)v / (double)0xFFEFu);
}

static uint16_t count(rd_t *r, int cap)
{
    unsigned v = u8(r);
    /* 0..cap mostly; 250..255 go over capacity (cap + 1, 1000, 65535) */
    if (v >= 250u) {
        return v == 255u ? 65535u : (v == 254u ? 1000u : (uint16_t)(cap + 1 + (int)(v - 250u)));
    }
    return (uint16_t)(v % (unsigned)(cap + 1));
}

static void read_world(rd_t *r, cormp_world_t *w)
{
    int i, k;
    cormp_world_clear(w);
    w->ego.speed_mps = dbl(r, -5.0, 60.0);
    w->ego.accel_mps2 = dbl(r, -10.0, 10.0);
    w->ego.yaw_rate_rps = dbl(r, -1.0, 1.0);
    w->ego.lat_offset_m = dbl(r, -4.0, 4.0);
    w->ego.heading_rad = dbl(r, -3.5, 3.5);
    w->ego.length_m = dbl(r, -1.0, 20.0);
    w->ego.width_m = dbl(r, -1.0, 4.0);

    w->n_lane = count(r, CORMP_MAX_LANES);
    for (i = 0; i < CORMP_MAX_LANES && i < w->n_lane; i++) {
        cormp_lane_t *l = &w->lane[i];
        l->id = (int32_t)u8(r) - 8;
        l->rel_index = (int8_t)((int)u8(r) % 21 - 10);
        l->c[0] = dbl(r, -20.0, 20.0);
        l->c[1] = dbl(r, -0.5, 0.5);
        l->c[2] = dbl(r, -0.01, 0.01);
        l->c[3] = dbl(r, -1e-4, 1e-4);
        l->x_start_m = dbl(r, -300.0, 100.0);
        l->x_end_m = dbl(r, -100.0, 500.0);
        l->width_m = dbl(r, -1.0, 6.0);
        l->mark_left = (uint8_t)u8(r);
        l->mark_right = (uint8_t)u8(r);
        l->speed_limit_mps = dbl(r, -1.0, 60.0);
        l->type = (uint8_t)u8(r);
        l->restricted = (uint8_t)u8(r);
        /* mostly valid small enums: keep the low bits most of the time */
        if ((l->type & 0x80u) == 0u) {
            l->type = (uint8_t)(l->type % CORMP_LANE_TYPE_COUNT);
            l->mark_left = (uint8_t)(l->mark_left % CORMP_MARK_COUNT);
            l->mark_right = (uint8_t)(l->mark_right % CORMP_MARK_COUNT);
            l->restricted = (uint8_t)(l->restricted & 1u);
        }
    }

    w->n_obj = count(r, CORMP_MAX_OBJECTS);
    for (i = 0; i < CORMP_MAX_OBJECTS && i < w->n_obj; i++) {
        cormp_object_t *o = &w->obj[i];
        o->id = (uint32_t)u8(r);
        o->cls = (uint8_t)u8(r);
        if ((o->cls & 0x80u) == 0u) {
            o->cls = (uint8_t)(o->cls % CORMP_CLASS_COUNT);
        }
        o->x_m = dbl(r, -200.0, 300.0);
        o->y_m = dbl(r, -20.0, 20.0);
        o->heading_rad = dbl(r, -3.5, 3.5);
        o->vx_mps = dbl(r, -60.0, 60.0);
        o->vy_mps = dbl(r, -10.0, 10.0);
        o->length_m = dbl(r, -1.0, 25.0);
        o->width_m = dbl(r, -1.0, 4.0);
        o->exist_prob = dbl(r, -0.1, 1.1);
        o->pos_std_m = dbl(r, -0.5, 5.0);
    }

    w->n_light = count(r, CORMP_MAX_LIGHTS);
    for (i = 0; i < CORMP_MAX_LIGHTS && i < w->n_light; i++) {
        w->light[i].lane_id = (int32_t)u8(r) - 8;
        w->light[i].state = (uint8_t)u8(r);
        if ((w->light[i].state & 0x80u) == 0u) {
            w->light[i].state = (uint8_t)(w->light[i].state % CORMP_LIGHT_COUNT);
        }
        w->light[i].stop_line_x_m = dbl(r, -50.0, 300.0);
    }
    w->n_crosswalk = count(r, CORMP_MAX_CROSSWALKS);
    for (i = 0; i < CORMP_MAX_CROSSWALKS && i < w->n_crosswalk; i++) {
        w->crosswalk[i].x_near_m = dbl(r, -50.0, 300.0);
        w->crosswalk[i].x_far_m = dbl(r, -50.0, 300.0);
        w->crosswalk[i].y_right_m = dbl(r, -20.0, 20.0);
        w->crosswalk[i].y_left_m = dbl(r, -20.0, 20.0);
    }
    k = (int)u8(r);
    w->route.valid = (uint8_t)(k & 0x81);
    w->route.ap_lane_rel = (int8_t)((int)u8(r) % 21 - 10);
    w->route.dist_to_required_m = dbl(r, -100.0, 5000.0);
}

static cormp_ctx_t g_ctx[2];
static cormp_world_t g_world;
static cormp_output_t g_out[2];
static cormp_params_t g_params;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rd_t r = {data, size, 0};
    unsigned cfg = u8(&r), cycles = 1u + u8(&r) % 8u, c;
    int64_t now = 1000000000000LL;
    int i, j;

    cormp_params_default(&g_params);
    if (cfg & 1u) {
        g_params.profile = (uint8_t)((cfg >> 1) % CORMP_PROFILE_COUNT);
        if (g_params.profile == CORMP_PROFILE_CUSTOM) {
            for (i = 0; i < CORMP_N_RESOURCES; i++) {
                g_params.rank[i] = (uint8_t)(CORMP_N_RESOURCES - i);
            }
        } else {
            FUZZ_CHECK(cormp_profile_rank(g_params.profile, g_params.rank) == CORMP_OK, "profile rank");
        }
        g_params.ap_policy = (uint8_t)((cfg >> 3) & 1u);
    }
    for (j = 0; j < 2; j++) {
        FUZZ_CHECK(cormp_init(&g_ctx[j], &g_params) == CORMP_OK, "init with valid params");
    }

    read_world(&r, &g_world);
    for (c = 0; c < cycles; c++) {
        cormp_status_t st[2];
        int step = (int)u8(&r);
        /* 0 and 1 do not advance the clock (must be refused); else 10..2540 ms */
        now += step <= 1 ? -(int64_t)step * 1000 : (int64_t)step * 10000;
        g_world.utime_us = now - 20000;
        for (j = 0; j < 2; j++) {
            memset(&g_out[j], 0, sizeof g_out[j]);
            st[j] = cormp_step(&g_ctx[j], &g_world, now, &g_out[j]);
            if (st[j] == CORMP_ERR_TIME) {
                FUZZ_CHECK(step <= 1 || c == 0, "time error although time advanced");
            }
            cormp_fuzz_check_output(&g_out[j], st[j], &g_params);
        }
        FUZZ_CHECK(st[0] == st[1] && memcmp(&g_out[0], &g_out[1], sizeof g_out[0]) == 0,
                   "two contexts fed the same inputs disagree at cycle %u", c);
        /* the scene moves on: the objects by their velocity, the ego by its speed */
        for (i = 0; i < CORMP_MAX_OBJECTS && i < g_world.n_obj; i++) {
            g_world.obj[i].x_m += (g_world.obj[i].vx_mps - g_world.ego.speed_mps) * 0.1;
            g_world.obj[i].y_m += g_world.obj[i].vy_mps * 0.1;
        }
        g_world.ego.lat_offset_m += dbl(&r, -0.5, 0.5);
    }
    return 0;
}
