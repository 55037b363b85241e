/*
 * The recorded driver's own decisions, detected from the ego over time.
 *
 * Lateral: the id of the lane with relative index 0 changes to the id that
 * was the lane at relative index +1 (change left) or -1 (change right) in the
 * previous cycle, and stays that lane for at least hold_s (default 1 s): for
 * round(hold_s * rate_hz) cycles counting the crossing one (at 10 Hz the
 * crossing cycle and the 9 after it, the dwell rule of the CommonRoad
 * converter, so both count the same lane changes). The
 * change is dated at the first cycle in the new lane (where the ego's centre
 * crossed the boundary). A return to the origin lane within hold_s cancels
 * it (the ego wobbling on the line); an id change to a lane that was not a
 * neighbour (perception renumbered its lanes, a lane ended) is counted as a
 * lane-id jump, not a lane change. A change still unconfirmed when the log
 * ends is not counted.
 *
 * Longitudinal, per cycle from the ego's speed v and acceleration a:
 *   STOP if v < stop_speed_mps (0.5), else ACC if a > hold_accel_mps2 (0.3),
 *   DEC if a < -hold_accel_mps2, else HOLD.
 */
#ifndef CORMP_REPLAY_DRIVER_H
#define CORMP_REPLAY_DRIVER_H

#include <stdint.h>

#include "cormp/world.h"

typedef enum { CORMP_LAT_NLC = 0, CORMP_LAT_CLL = 1, CORMP_LAT_CLR = 2, CORMP_LAT_DIR_COUNT = 3 } cormp_lat_dir_t;

typedef enum {
    CORMP_LON_ACC = 0,
    CORMP_LON_HOLD = 1,
    CORMP_LON_DEC = 2,
    CORMP_LON_STOP = 3,
    CORMP_LON_COUNT = 4
} cormp_lon_dec_t;

typedef struct {
    double hold_s;           /* a lane change counts once the new lane is kept this long, default 1 */
    double rate_hz;          /* cycle rate the detection is fed at, default 10 */
    double hold_accel_mps2;  /* |a| below: HOLD, default 0.3 */
    double stop_speed_mps;   /* v below: STOP, default 0.5 */
} cormp_driver_params_t;

/* A confirmed lane change of the driver. */
typedef struct {
    uint8_t dir;             /* CORMP_LAT_CLL or CORMP_LAT_CLR */
    uint64_t cycle;          /* replay cycle at which the ego was first in the new lane */
    int64_t utime_us;        /* that cycle's time */
    int32_t from_lane_id, to_lane_id;
} cormp_driver_change_t;

typedef struct {
    cormp_driver_params_t p;
    uint8_t has_cur;
    int32_t cur_id;          /* lane 0 id in the last valid cycle */
    int32_t cur_left_id, cur_right_id; /* its neighbours then (-1: none) */
    uint8_t pending;
    cormp_driver_change_t pend;
    uint32_t pend_cycles;    /* cycles in the new lane so far, the crossing one included */
    uint32_t hold_cycles;    /* round(hold_s * rate_hz), at least 1 */
    uint64_t lane_id_jumps;
    uint64_t cancelled;      /* changes undone within hold_s */
    uint64_t changes[CORMP_LAT_DIR_COUNT];
} cormp_driver_t;

void cormp_driver_params_default(cormp_driver_params_t *p);
void cormp_driver_init(cormp_driver_t *d, const cormp_driver_params_t *p);

/*
 * Feed one cycle. world may be NULL (no usable ego or road this cycle:
 * detection pauses). Returns 1 and fills *confirmed when a lane change is
 * confirmed in this cycle (its cycle and time are those of the crossing,
 * up to hold_s earlier), else 0.
 */
int cormp_driver_step(cormp_driver_t *d, const cormp_world_t *world, uint64_t cycle, int64_t now_us,
                      cormp_driver_change_t *confirmed);

/* Longitudinal decision from speed and acceleration. */
uint8_t cormp_driver_lon(const cormp_driver_params_t *p, double speed_mps, double accel_mps2);

/* The id of the lane at relative index rel in w, -1 if there is none. */
int32_t cormp_lane_id_at(const cormp_world_t *w, int rel);

const char *cormp_lat_dir_str(int d);   /* "NLC", "CLL", "CLR" */
const char *cormp_lon_dec_str(int d);   /* "ACC", "HOLD", "DEC", "STOP" */

#endif /* CORMP_REPLAY_DRIVER_H */
