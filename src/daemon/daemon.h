/*
 * cormpd: the planner process beside the vehicle middleware.
 *
 * One cormpd_t (static in main.c) holds everything: the LCM handle, the
 * adapter, the planner context, counters and the output buffers. After
 * cormpd_open() nothing in here allocates; what liblcm allocates is its
 * own business (see README).
 *
 * Each tick: drain every pending LCM message (latest wins per channel),
 * apply a pending command, build the world, plan (or fall back with the
 * reason), publish MANEUVER, and once a second STATUS.
 */
#ifndef CORMP_DAEMON_DAEMON_H
#define CORMP_DAEMON_DAEMON_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "adapter.h"
#include "config.h"
#include "cormp/cormp.h"

/* Cycle times kept for the STATUS min/median/max: the cycles of the last
 * second, at most this many (the rate is at most 50 Hz). */
#define CORMPD_WINDOW 64
/* Messages handled per tick at most (a bound for the drain loop). */
#define CORMPD_MAX_DRAIN 100000

typedef struct cormpd cormpd_t;

typedef struct {
    cormpd_t *d;
    int ch;
} cormpd_sub_t;

struct cormpd {
    cormpd_config_t cfg;
    lcm_t *lcm;
    cormpd_sub_t sub[CORMP_N_CHANNELS];
    cormp_adapter_t ad;
    cormp_ctx_t ctx;
    cormp_params_t params;      /* current parameters (profile switches change them) */
    cormp_world_t world;
    cormp_output_t out;
    uint8_t engaged;
    int64_t now_us;             /* receiver time of the tick being processed */
    int64_t last_now_us;
    int64_t next_status_us;

    /* counters */
    int64_t cycles, fallbacks, overruns, rebases, lcm_errors, publish_errors;
    int64_t commands, commands_rejected, clock_steps, rx_rejected;
    int64_t drained_last, drained_max;
    uint8_t last_fallback, last_stale_mask;
    int32_t last_status;        /* build/step status of the last cycle */
    int32_t cycle_us[CORMPD_WINDOW];
    int n_cycle_us;
    int window_fallbacks;
    int window_lcm_errors;

    uint8_t tx[CORMP_MANEUVER_MAX_BYTES];
    uint8_t stx[CORMP_STATUS_MAX_BYTES];
};

/* Open LCM at cfg->url, subscribe the input channels, initialise adapter and
 * planner. On error returns a negative status and a message in err that
 * says what to do (e.g. the multicast route for udpm). */
CORMP_CHECK cormp_status_t cormpd_open(cormpd_t *d, const cormpd_config_t *cfg, char *err, size_t errlen);

/* Handle every pending LCM message without blocking (at most
 * CORMPD_MAX_DRAIN), with now_us as the receiver time. Returns the number
 * handled, or -1 after an LCM error (counted). */
int cormpd_drain(cormpd_t *d, int64_t now_us);

/* One cycle at now_us (wall-clock microseconds, the clock of the input
 * utimes): drain, command, world, plan or fallback, MANEUVER, and STATUS
 * when a second has passed since the last one. Returns the cycle's status
 * (CORMP_OK for a planned decision; the reason of a fallback otherwise). */
cormp_status_t cormpd_tick(cormpd_t *d, int64_t now_us);

/* The fixed-rate loop until *stop becomes non-zero (SIGINT/SIGTERM): the
 * deadline advances by one period on CLOCK_MONOTONIC (no drift); a cycle
 * that ends after the next deadline is an overrun, and after more than a
 * period behind the deadline is re-based to now (counted in rebases). */
void cormpd_run(cormpd_t *d, const volatile sig_atomic_t *stop);

/* Publish STATUS now (also called by the tick at 1 Hz). */
void cormpd_publish_status(cormpd_t *d, int64_t now_us);

void cormpd_close(cormpd_t *d);

/* Wall-clock microseconds (CLOCK_REALTIME). */
int64_t cormpd_wall_us(void);

#endif /* CORMP_DAEMON_DAEMON_H */
