/*
 * Synthetic drive writer (see synth.h).
 */
#include "synth.h"

#include <math.h>
#include <string.h>

#include "cormp_ego_msg_t.h"
#include "cormp_objects_msg_t.h"
#include "cormp_road_msg_t.h"
#include "eventlog.h"

#define PI 3.14159265358979323846

void cormp_synth_default(cormp_synth_t *s)
{
    memset(s, 0, sizeof *s);
    s->duration_s = 60.0;
    s->rate_hz = 10.0;
    s->t0_us = 1700000000000000;
    s->n_lanes = 3;
    s->start_lane = 0;
    s->n_objects = 0;
    s->ego_speed_mps = 25.0;
    s->speed_limit_mps = 30.0;
    s->lc_duration_s = 4.0;
    s->seed = 1;
}

/* Lateral offset contributed by one lane change started at ts in dir. */
static double lc_y(double t, double ts, double dur, int dir)
{
    if (t <= ts) {
        return 0.0;
    }
    double f = t >= ts + dur ? 1.0 : 0.5 * (1.0 - cos(PI * (t - ts) / dur));
    return dir * CORMP_SYNTH_LANE_W * f;
}

double cormp_synth_ego_y(const cormp_synth_t *s, double t_s)
{
    double y = s->start_lane * CORMP_SYNTH_LANE_W;
    for (int i = 0; i < s->n_lc && i < CORMP_SYNTH_MAX_LC; i++) {
        y += lc_y(t_s, s->lc_start_s[i], s->lc_duration_s, s->lc_dir[i]);
    }
    if (s->lc_every_s > 0.0) {
        /* Periodic changes: left, right, left, ... so the ego stays on the road. */
        long n = (long)floor(t_s / s->lc_every_s);
        double y_per = 0.0;
        if (n >= 1) {
            /* after n - 1 completed changes the ego is back in its lane when n - 1 is even */
            int dir = (n % 2 == 1) ? 1 : -1;
            y_per = (dir > 0 ? 0.0 : CORMP_SYNTH_LANE_W) + lc_y(t_s, (double)n * s->lc_every_s, s->lc_duration_s, dir);
        }
        y += y_per;
    }
    return y;
}

static uint32_t lcg(uint32_t *st)
{
    *st = *st * 1664525u + 1013904223u;
    return *st;
}

/* Static: the objects message is large. */
static cormp_objects_msg_t g_objs;
static cormp_road_msg_t g_road;
static uint8_t g_buf[65536];

cormp_status_t cormp_synth_write(const cormp_synth_t *s, const char *path, uint64_t *n_events)
{
    static cormp_eventlog_writer_t wr;
    if (s == NULL || path == NULL || s->n_lanes < 1 || s->n_lanes > 8 || s->n_objects < 0 || s->n_objects > 64 ||
        !(s->rate_hz > 0.0) || !(s->duration_s >= 0.0)) {
        return CORMP_ERR_RANGE;
    }
    cormp_status_t st = cormp_eventlog_create(&wr, path);
    if (st != CORMP_OK) {
        return st;
    }
    /* Object i keeps to one side of the ego (ahead or behind, 25..145 m away)
     * and drifts around its place: rel(t) = base + amp sin(w t + phase), so
     * traffic moves relative to the ego but never drives through it. */
    double base[64] = {0}, amp[64] = {0}, omega[64] = {0}, phase[64] = {0};
    uint32_t rng = s->seed;
    for (int i = 0; i < s->n_objects; i++) {
        int slot = i / s->n_lanes;
        double side = (slot % 2 == 0) ? 1.0 : -1.0;
        base[i] = side * (35.0 + 100.0 * (double)(lcg(&rng) % 1000) / 1000.0 + 2.0 * (double)slot);
        amp[i] = 3.0 + 7.0 * (double)(lcg(&rng) % 1000) / 1000.0;
        omega[i] = 0.02 + 0.08 * (double)(lcg(&rng) % 1000) / 1000.0;
        phase[i] = 6.283 * (double)(lcg(&rng) % 1000) / 1000.0;
    }
    uint64_t n_cycles = (uint64_t)floor(s->duration_s * s->rate_hz) + 1;
    uint64_t events = 0;
    double period = 1.0 / s->rate_hz;
    for (uint64_t k = 0; k < n_cycles && st == CORMP_OK; k++) {
        double t = (double)k * period;
        int64_t utime = s->t0_us + (int64_t)llround(t * 1e6);
        double y = cormp_synth_ego_y(s, t);
        double dy = (cormp_synth_ego_y(s, t + 0.01) - y) / 0.01;
        long lane = lround(y / CORMP_SYNTH_LANE_W);
        if (lane < 0) {
            lane = 0;
        }
        if (lane >= s->n_lanes) {
            lane = s->n_lanes - 1;
        }
        double x_e = s->ego_speed_mps * t;

        cormp_ego_msg_t ego;
        memset(&ego, 0, sizeof ego);
        ego.utime = utime;
        ego.seq = (int64_t)k + 1;
        ego.speed_mps = s->ego_speed_mps;
        ego.accel_mps2 = 0.0;
        ego.lat_offset_m = y - (double)lane * CORMP_SYNTH_LANE_W;
        ego.heading_rad = atan2(dy, s->ego_speed_mps);
        ego.length_m = 4.6;
        ego.width_m = 1.9;
        ego.odom_x_m = x_e;
        ego.odom_y_m = y;
        int n = cormp_ego_msg_t_encode(g_buf, 0, (int)sizeof g_buf, &ego);
        st = n > 0 ? cormp_eventlog_write(&wr, "CORMP_EGO", utime, g_buf, n) : CORMP_ERR_CAPACITY;

        memset(&g_objs, 0, sizeof g_objs);
        g_objs.utime = utime;
        g_objs.seq = (int64_t)k + 1;
        g_objs.n_obj = (int16_t)s->n_objects;
        for (int i = 0; i < s->n_objects; i++) {
            cormp_object_msg_t *o = &g_objs.obj[i];
            o->id = i + 1;
            o->cls = 1;
            o->x_m = base[i] + amp[i] * sin(omega[i] * t + phase[i]);
            o->y_m = (double)(i % s->n_lanes) * CORMP_SYNTH_LANE_W - y;
            o->vx_mps = s->ego_speed_mps + amp[i] * omega[i] * cos(omega[i] * t + phase[i]);
            o->length_m = 4.5;
            o->width_m = 1.8;
            o->exist_prob = 1.0;
            o->pos_std_m = 0.1;
        }
        if (st == CORMP_OK) {
            n = cormp_objects_msg_t_encode(g_buf, 0, (int)sizeof g_buf, &g_objs);
            st = n > 0 ? cormp_eventlog_write(&wr, "CORMP_OBJECTS", utime, g_buf, n) : CORMP_ERR_CAPACITY;
        }

        memset(&g_road, 0, sizeof g_road);
        g_road.utime = utime;
        g_road.seq = (int64_t)k + 1;
        g_road.n_lane = (int16_t)s->n_lanes;
        for (int j = 0; j < s->n_lanes; j++) {
            cormp_lane_msg_t *l = &g_road.lane[j];
            l->id = 100 + j;
            l->rel_index = (int8_t)(j - lane);
            l->c[0] = (double)j * CORMP_SYNTH_LANE_W - y;
            l->x_start_m = -100.0;
            l->x_end_m = 1000.0;
            l->width_m = CORMP_SYNTH_LANE_W;
            l->mark_left = (int8_t)(j == s->n_lanes - 1 ? 4 : 1);
            l->mark_right = (int8_t)(j == 0 ? 4 : 1);
            l->speed_limit_mps = s->speed_limit_mps;
        }
        if (st == CORMP_OK) {
            n = cormp_road_msg_t_encode(g_buf, 0, (int)sizeof g_buf, &g_road);
            st = n > 0 ? cormp_eventlog_write(&wr, "CORMP_ROAD", utime, g_buf, n) : CORMP_ERR_CAPACITY;
        }
        events += 3;
    }
    cormp_status_t fin = cormp_eventlog_finish(&wr);
    if (n_events != NULL) {
        *n_events = events;
    }
    return st != CORMP_OK ? st : fin;
}
