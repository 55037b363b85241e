/*
 * cormp-replay: open-loop replay of an LCM event log through the same
 * adapter and pipeline as the daemon, on a simulated clock.
 *
 * Clock: cycle k runs at t_k = t_0 + k * period, t_0 the first record's
 * utime, period = 1 / rate. Every event with utime <= t_k is handed to the
 * adapter (with now = t_k) before cycle k; the replay ends with the first
 * cycle after the last event. A gap of more than max_gap_s without events
 * skips the empty cycles (counted). Nothing in the outputs depends on the
 * wall clock: the same log and options give the same bytes.
 */
#ifndef CORMP_REPLAY_REPLAY_H
#define CORMP_REPLAY_REPLAY_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "adapter.h"
#include "baselines.h"
#include "compare.h"
#include "cormp/cormp.h"
#include "driver.h"
#include "eventlog.h"

#define CORMP_REPLAY_RING 512 /* cycles held back until the driver's lane changes are confirmed */

typedef struct {
    const char *log_path;
    const char *out_dir;     /* NULL: no files written */
    double rate_hz;          /* [1, 50], default 10 */
    double speed;            /* 0: as fast as possible; > 0: paced to speed x real time and published */
    const char *lcm_url;     /* for --speed; default udpm://239.255.76.67:7667?ttl=0 */
    double window_s;         /* agreement window before the driver's change, default 5 */
    double after_s;          /* and after it, default 1 */
    double max_gap_s;        /* event gaps longer than this skip cycles, default 60 */
    cormp_params_t params;
    cormp_adapter_config_t adcfg;
    cormp_driver_params_t dp;
    cormp_baseline_params_t bp;
    /* Optional: set to non-zero (e.g. by a SIGINT handler) to end the replay
     * after the current cycle; the outputs and summary are still written. */
    volatile sig_atomic_t *stop;
} cormp_replay_opts_t;

/* One cycle as written to cycles.jsonl / cycles.csv. */
typedef struct {
    uint8_t feasible, reject;
    double mu[CORMP_N_RESOURCES];
    uint8_t state[CORMP_N_RESOURCES];
    double value;
} cormp_rec_eval_t;

typedef struct {
    double t_s;
    int64_t utime;
    uint64_t cycle;
    uint8_t decision, fallback, lat_mode;
    double target_speed_mps, accel_cmd_mps2, margin;
    double ego_speed_mps, ego_accel_mps2;
    int32_t ego_lane_id;
    uint8_t driver_lat, driver_lon;
    uint8_t bl_lat[CORMP_N_BASELINES];
    double bl_speed[CORMP_N_BASELINES];
    cormp_rec_eval_t m[CORMP_N_MANEUVERS];
} cormp_cycle_rec_t;

/* Event accounting: read = used + rejected + other_channels. */
typedef struct {
    uint64_t read, used, rejected, other_channels;
    uint64_t rejected_by[CORMP_N_CHANNELS][CORMP_N_RX_REASONS];
    uint64_t output_channels;   /* of other_channels: MANEUVER/STATUS in the input (not copied) */
    uint64_t utime_out_of_range;/* of read: utimes outside [0, 2^62], never move the clock */
    cormp_eventlog_stats_t log;
} cormp_replay_events_t;

typedef struct {
    cormp_replay_events_t ev;
    uint64_t cycles, fallback_cycles, valid_cycles, skipped_cycles;
    int64_t first_us, last_us;
    cormp_agree_t agree[CORMP_N_PLANNERS];
    uint64_t driver_changes[2];   /* left, right */
    uint64_t lane_id_jumps;
    uint64_t commands_refused;    /* profile commands the core refused (invalid ranking) */
    uint8_t interrupted;          /* ended early through opts.stop */
} cormp_replay_result_t;

/* All replay state; large (a few MB), allocate it statically. */
typedef struct {
    cormp_replay_opts_t o;
    cormp_eventlog_reader_t rd;
    cormp_eventlog_writer_t wr;
    uint8_t write_files;
    FILE *jsonl, *csv;
    cormp_adapter_t ad;
    cormp_ctx_t ctx;
    cormp_world_t world;
    cormp_output_t out;
    cormp_driver_t drv;
    cormp_compare_t cmp;
    cormp_cycle_rec_t ring[CORMP_REPLAY_RING];
    uint64_t ring_head, ring_count; /* ring_head: cycle number of the oldest held record */
    uint64_t ring_delay;
    union {
        uint8_t maneuver[CORMP_MANEUVER_MAX_BYTES];
        uint8_t status[CORMP_STATUS_MAX_BYTES];
    } enc; /* one encoded output at a time, large enough for either */
    uint8_t engaged;
    int64_t next_status_us;
    void *lcm;                 /* lcm_t * when publishing */
    int64_t wall0_ns;
    cormp_replay_result_t res;
} cormp_replay_t;

/* Defaults for everything but log_path and out_dir. */
void cormp_replay_opts_default(cormp_replay_opts_t *o);

/* Run one replay. Returns CORMP_OK, or CORMP_ERR_IO (log or output files),
 * CORMP_ERR_CONFIG (bad options or parameters); *err names the problem. */
CORMP_CHECK cormp_status_t cormp_replay_run(cormp_replay_t *r, const cormp_replay_opts_t *o, const char **err);

#endif /* CORMP_REPLAY_REPLAY_H */
