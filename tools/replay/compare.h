/*
 * Comparison of the planners' lateral proposals with the recorded driver's
 * lane changes, and the efficiency table (average speed and acceleration).
 *
 * A planner's proposals are kept as episodes: maximal runs of consecutive
 * cycles in which it proposed the same direction. A driver lane change at
 * t_d is matched by a planner that proposed the same direction at some time
 * in [t_d - window_s, t_d + after_s]; its lead time is t_d minus the first
 * proposal time inside that window (so at most window_s; negative when the
 * planner only proposed it after the driver). An episode that overlaps no
 * such window of a driver change in its direction is a lane change proposed
 * that the driver never made.
 *
 * Efficiency: over the cycles planned on a valid world, the mean of the
 * driver's ego speed and acceleration, and of each planner's target speed and
 * commanded acceleration.
 */
#ifndef CORMP_REPLAY_COMPARE_H
#define CORMP_REPLAY_COMPARE_H

#include <stdint.h>

#include "driver.h"

#define CORMP_CMP_MAX_CHANGES 4096
#define CORMP_CMP_MAX_EPISODES 16384

typedef enum {
    CORMP_PL_CORMP = 0,
    CORMP_PL_MOBIL = 1,
    CORMP_PL_SM1 = 2,
    CORMP_PL_UTILITY = 3,
    CORMP_N_PLANNERS = 4
} cormp_planner_id_t;

/* Rows of the efficiency table: the driver, then the planners. */
#define CORMP_EFF_DRIVER 0
#define CORMP_N_EFF (1 + CORMP_N_PLANNERS)

typedef struct {
    int64_t start_us, end_us;
} cormp_episode_t;

typedef struct {
    uint32_t driver;     /* driver lane changes in this direction */
    uint32_t matched;
    double share;        /* matched / driver, 0 when driver = 0 */
    double mean_lead_s;  /* over the matched ones, 0 when none */
} cormp_agree_dir_t;

typedef struct {
    cormp_agree_dir_t dir[2];        /* [0] left, [1] right */
    uint32_t proposed_not_made[2];   /* left, right */
    uint32_t episodes[2];
} cormp_agree_t;

typedef struct {
    double window_s, after_s;
    int64_t change_us[2][CORMP_CMP_MAX_CHANGES];
    uint32_t n_change[2];
    cormp_episode_t ep[CORMP_N_PLANNERS][2][CORMP_CMP_MAX_EPISODES];
    uint32_t n_ep[CORMP_N_PLANNERS][2];
    uint8_t open[CORMP_N_PLANNERS][2];
    uint64_t dropped;                /* changes or episodes over capacity */
    double speed_sum[CORMP_N_EFF], accel_sum[CORMP_N_EFF];
    uint64_t n_eff;
} cormp_compare_t;

void cormp_compare_init(cormp_compare_t *c, double window_s, double after_s);

/* A confirmed driver lane change (dir CORMP_LAT_CLL or CLR) at utime_us;
 * calls must come in time order. */
void cormp_compare_driver_change(cormp_compare_t *c, uint8_t dir, int64_t utime_us);

/* One cycle's lateral proposal of each planner (cormp_lat_dir_t), in time order. */
void cormp_compare_proposals(cormp_compare_t *c, int64_t utime_us, const uint8_t lat[CORMP_N_PLANNERS]);

/* One valid cycle's speeds and accelerations: [0] driver, [1 + planner]. */
void cormp_compare_efficiency(cormp_compare_t *c, const double speed[CORMP_N_EFF], const double accel[CORMP_N_EFF]);

/* Close open episodes and compute the agreement of every planner. */
void cormp_compare_finish(cormp_compare_t *c, cormp_agree_t agree[CORMP_N_PLANNERS]);

/* Means of the efficiency table (0 when no valid cycle). */
double cormp_compare_avg_speed(const cormp_compare_t *c, int row);
double cormp_compare_avg_accel(const cormp_compare_t *c, int row);

const char *cormp_planner_str(int p); /* "cormp", "mobil", "sm1", "utility" */
const char *cormp_eff_row_str(int r); /* "driver", then the planners */

#endif /* CORMP_REPLAY_COMPARE_H */
