/*
 * Driver decision detection; the rules are documented in driver.h.
 */
#include "driver.h"

#include <math.h>
#include <stddef.h>

void cormp_driver_params_default(cormp_driver_params_t *p)
{
    p->hold_s = 1.0;
    p->rate_hz = 10.0;
    p->hold_accel_mps2 = 0.3;
    p->stop_speed_mps = 0.5;
}

void cormp_driver_init(cormp_driver_t *d, const cormp_driver_params_t *p)
{
    cormp_driver_t zero = {0};
    *d = zero;
    d->p = *p;
    d->cur_id = -1;
    d->cur_left_id = -1;
    d->cur_right_id = -1;
    double h = floor(p->hold_s * p->rate_hz + 0.5);
    d->hold_cycles = h >= 1.0 ? (h <= 1e6 ? (uint32_t)h : 1000000u) : 1u;
}

int32_t cormp_lane_id_at(const cormp_world_t *w, int rel)
{
    uint16_t n = w->n_lane <= CORMP_MAX_LANES ? w->n_lane : CORMP_MAX_LANES;
    for (uint16_t i = 0; i < n; i++) {
        if (w->lane[i].rel_index == rel) {
            return w->lane[i].id;
        }
    }
    return -1;
}

int cormp_driver_step(cormp_driver_t *d, const cormp_world_t *world, uint64_t cycle, int64_t now_us,
                      cormp_driver_change_t *confirmed)
{
    if (world == NULL) {
        return 0;
    }
    int32_t id = cormp_lane_id_at(world, 0);
    if (id < 0) {
        return 0;
    }
    int result = 0;
    if (!d->has_cur) {
        d->has_cur = 1;
    } else if (id != d->cur_id) {
        if (d->pending && id == d->pend.from_lane_id) {
            d->pending = 0; /* back in the origin lane before hold_s: no lane change */
            d->cancelled++;
        } else if (id == d->cur_left_id || id == d->cur_right_id) {
            if (d->pending) {
                d->cancelled++; /* a second change before the first was held */
            }
            d->pending = 1;
            d->pend.dir = id == d->cur_left_id ? CORMP_LAT_CLL : CORMP_LAT_CLR;
            d->pend.cycle = cycle;
            d->pend.utime_us = now_us;
            d->pend.from_lane_id = d->cur_id;
            d->pend.to_lane_id = id;
            d->pend_cycles = 0;
        } else {
            d->pending = 0;
            d->lane_id_jumps++;
        }
    }
    if (d->pending && id == d->pend.to_lane_id) {
        d->pend_cycles++;
    }
    if (d->pending && d->pend_cycles >= d->hold_cycles) {
        d->pending = 0;
        d->changes[d->pend.dir]++;
        if (confirmed != NULL) {
            *confirmed = d->pend;
        }
        result = 1;
    }
    d->cur_id = id;
    d->cur_left_id = cormp_lane_id_at(world, 1);
    d->cur_right_id = cormp_lane_id_at(world, -1);
    return result;
}

uint8_t cormp_driver_lon(const cormp_driver_params_t *p, double speed_mps, double accel_mps2)
{
    if (!(speed_mps >= p->stop_speed_mps)) {
        return CORMP_LON_STOP;
    }
    if (accel_mps2 > p->hold_accel_mps2) {
        return CORMP_LON_ACC;
    }
    if (accel_mps2 < -p->hold_accel_mps2) {
        return CORMP_LON_DEC;
    }
    return CORMP_LON_HOLD;
}

const char *cormp_lat_dir_str(int d)
{
    static const char *const names[CORMP_LAT_DIR_COUNT] = {"NLC", "CLL", "CLR"};
    return d >= 0 && d < CORMP_LAT_DIR_COUNT ? names[d] : "NLC";
}

const char *cormp_lon_dec_str(int d)
{
    static const char *const names[CORMP_LON_COUNT] = {"ACC", "HOLD", "DEC", "STOP"};
    return d >= 0 && d < CORMP_LON_COUNT ? names[d] : "HOLD";
}
