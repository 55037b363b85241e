/*
 * Deterministic synthetic drive written as an LCM event log of the project's
 * types (CORMP_EGO, CORMP_OBJECTS, CORMP_ROAD at the given rate), for the
 * replay benchmark and tests.
 *
 * World: a straight highway of n_lanes lanes, 3.5 m wide, lane k (0 = the
 * rightmost) has id 100 + k and its centre at y = 3.5 k. The ego drives at
 * ego_speed_mps; lane changes follow the script (start time, direction,
 * lc_duration_s, a half-cosine lateral profile). Objects: n_objects cars,
 * object i in lane i % n_lanes at a speed from a fixed pseudo-random
 * sequence (seed), ahead of or behind the ego at 25..145 m, drifting around
 * their place (they never drive through the ego).
 */
#ifndef CORMP_REPLAY_SYNTH_H
#define CORMP_REPLAY_SYNTH_H

#include <stdint.h>

#include "cormp/status.h"

#define CORMP_SYNTH_MAX_LC 64
#define CORMP_SYNTH_LANE_W 3.5

typedef struct {
    double duration_s;        /* default 60 */
    double rate_hz;           /* messages per second per channel, default 10 */
    int64_t t0_us;            /* utime of the first messages, default 1.7e15 */
    int n_lanes;              /* 1..8, default 3 */
    int start_lane;           /* default 0 (rightmost) */
    int n_objects;            /* 0..64, default 0 */
    double ego_speed_mps;     /* default 25 */
    double speed_limit_mps;   /* default 30 */
    double lc_duration_s;     /* default 4 */
    int n_lc;                 /* scripted ego lane changes */
    double lc_start_s[CORMP_SYNTH_MAX_LC];
    int8_t lc_dir[CORMP_SYNTH_MAX_LC]; /* +1 left, -1 right */
    double lc_every_s;        /* > 0: also change lanes every lc_every_s, alternating left / right */
    uint32_t seed;            /* default 1 */
} cormp_synth_t;

void cormp_synth_default(cormp_synth_t *s);

/* Write the drive to path; *n_events (optional) gets the number of records. */
CORMP_CHECK cormp_status_t cormp_synth_write(const cormp_synth_t *s, const char *path, uint64_t *n_events);

/* The ego's lateral position (m, lane 0 centre = 0) at t_s seconds. */
double cormp_synth_ego_y(const cormp_synth_t *s, double t_s);

#endif /* CORMP_REPLAY_SYNTH_H */
