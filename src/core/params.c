/*
 * Parameters: defaults (DESIGN section 2, sources in include/cormp/params.h),
 * validation, the paper's profiles and the Rank Order Centroid weights.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "internal.h"

/* Paper, profile table: rank[resource] (1 = most important).
 * Resource order: SAFETY, COMFORT, OBJECTIVE, APRIORI, ENERGY, CROWDEDNESS. */
static const uint8_t profile_rank[3][CORMP_N_RESOURCES] = {
    {1, 2, 3, 4, 5, 6}, /* Regular: safety, comfort, objective, a-priori, energy, crowdedness */
    {2, 3, 1, 4, 5, 6}, /* Aggressive: objective, safety, comfort, a-priori, energy, crowdedness */
    {2, 3, 5, 4, 1, 6}, /* Fuel-efficient: energy, safety, comfort, a-priori, objective, crowdedness */
};

void cormp_params_default(cormp_params_t *p)
{
    if (p == NULL) {
        return;
    }
    memset(p, 0, sizeof *p);
    p->rate_hz = 10.0;
    p->horizon_s = 4.0;
    p->dt_s = 0.1;
    p->ttc_min_s = 2.0;
    p->inflate_lon_m = 0.5;
    p->inflate_lat_m = 0.3;
    p->min_exist_prob = 0.3;
    p->sigma_k = 2.0;
    p->growth_mps = 0.1;
    p->rss_response_s = 0.75;
    p->rss_accel_max_mps2 = 3.5;
    p->rss_brake_min_mps2 = 4.0;
    p->rss_brake_max_mps2 = 8.0;
    p->safe_lat_m = 1.0;
    p->time_gap_s = 1.5;
    p->standstill_gap_m = 4.0;
    p->comfort_lon_full_mps2 = 1.0;
    p->comfort_lon_zero_mps2 = 3.5;
    p->comfort_lat_full_mps2 = 0.5;
    p->comfort_lat_zero_mps2 = 2.0;
    p->accel_mps2 = 1.0;
    p->decel_mps2 = 1.5;
    p->stop_decel_mps2 = 2.0;
    p->a_min_mps2 = -6.0;
    p->a_max_mps2 = 4.0;
    p->jerk_min_mps3 = -4.0;
    p->jerk_max_mps3 = 2.0;
    p->lc_duration_s = 6.0;
    p->lc_dwell_s = 2.0;
    p->lc_timeout_factor = 1.5;
    p->lc_abortable = 1.0;
    p->growth_lat_max_m = 0.1;
    p->amber_decel_mps2 = 3.0;
    p->speed_tol_mps = 0.0;
    p->mass_kg = 1800.0;
    p->ap_policy = CORMP_AP_KEEP_RIGHT;
    p->ap_lanes_zero = 2.0;
    p->ap_urgent_m = 300.0;
    p->ap_pass_margin_mps = 4.0;
    p->crowd_ahead_m = 60.0;
    p->crowd_behind_m = 30.0;
    p->crowd_ref = 6.0;
    p->state_acquired = 0.75;
    p->state_desired = 0.5;
    p->state_threatened = 0.25;
    p->profile = CORMP_PROFILE_REGULAR;
    memcpy(p->rank, profile_rank[0], sizeof p->rank);
    p->tie_eps = 1e-9;
    p->hysteresis = 0.02;
}

typedef struct {
    const char *name;
    size_t off;
    double lo, hi;
    uint8_t lo_open; /* 1: value must be > lo */
} range_t;

#define F(field, lo, hi, open) {#field, offsetof(cormp_params_t, field), lo, hi, open}
static const range_t ranges[] = {
    F(rate_hz, 1.0, 50.0, 0),
    F(horizon_s, 3.0, 5.0, 0),
    F(dt_s, 0.0, 0.5, 1),
    F(ttc_min_s, 0.0, 10.0, 0),
    F(inflate_lon_m, 0.0, 5.0, 0),
    F(inflate_lat_m, 0.0, 5.0, 0),
    F(min_exist_prob, 0.0, 1.0, 0),
    F(sigma_k, 0.0, 5.0, 0),
    F(growth_mps, 0.0, 2.0, 0),
    F(rss_response_s, 0.0, 3.0, 0),
    F(rss_accel_max_mps2, 0.0, 10.0, 0),
    F(rss_brake_min_mps2, 0.0, 15.0, 1),
    F(rss_brake_max_mps2, 0.0, 15.0, 1),
    F(safe_lat_m, 0.0, 10.0, 1),
    F(time_gap_s, 0.0, 10.0, 0),
    F(standstill_gap_m, 0.0, 50.0, 0),
    F(comfort_lon_full_mps2, 0.0, 10.0, 0),
    F(comfort_lon_zero_mps2, 0.0, 15.0, 1),
    F(comfort_lat_full_mps2, 0.0, 10.0, 0),
    F(comfort_lat_zero_mps2, 0.0, 15.0, 1),
    F(accel_mps2, 0.0, 10.0, 1),
    F(decel_mps2, 0.0, 15.0, 1),
    F(stop_decel_mps2, 0.0, 15.0, 1),
    F(a_min_mps2, -15.0, 0.0, 0),
    F(a_max_mps2, 0.0, 10.0, 1),
    F(jerk_min_mps3, -50.0, 0.0, 0),
    F(jerk_max_mps3, 0.0, 50.0, 1),
    F(lc_duration_s, 3.0, 6.0, 0),
    F(lc_dwell_s, 0.0, 60.0, 0),
    F(lc_timeout_factor, 1.0, 10.0, 0),
    F(lc_abortable, 0.0, 1.0, 0),
    F(growth_lat_max_m, 0.0, 5.0, 0),
    F(amber_decel_mps2, 0.0, 15.0, 0),
    F(speed_tol_mps, 0.0, 5.0, 0),
    F(mass_kg, 0.0, 1e5, 1),
    F(ap_lanes_zero, 0.0, 10.0, 1),
    F(ap_urgent_m, 0.0, 1e5, 0),
    F(ap_pass_margin_mps, 0.0, 100.0, 0),
    F(crowd_ahead_m, 0.0, 500.0, 0),
    F(crowd_behind_m, 0.0, 500.0, 0),
    F(crowd_ref, 0.0, 100.0, 1),
    F(state_acquired, 0.0, 1.0, 0),
    F(state_desired, 0.0, 1.0, 0),
    F(state_threatened, 0.0, 1.0, 0),
    F(tie_eps, 0.0, 0.1, 0),
    F(hysteresis, 0.0, 1.0, 0),
};
#undef F

static cormp_status_t bad(const char **bad_field, const char *name, cormp_status_t st)
{
    if (bad_field != NULL) {
        *bad_field = name;
    }
    return st;
}

cormp_status_t cormp_params_validate(const cormp_params_t *p, const char **bad_field)
{
    size_t i;
    if (bad_field != NULL) {
        *bad_field = NULL;
    }
    if (p == NULL) {
        return bad(bad_field, "params", CORMP_ERR_NULL);
    }
    for (i = 0; i < sizeof ranges / sizeof ranges[0]; i++) {
        double v;
        memcpy(&v, (const unsigned char *)p + ranges[i].off, sizeof v);
        if (!isfinite(v)) {
            return bad(bad_field, ranges[i].name, CORMP_ERR_NOT_FINITE);
        }
        if (v > ranges[i].hi || v < ranges[i].lo || (ranges[i].lo_open && v <= ranges[i].lo)) {
            return bad(bad_field, ranges[i].name, CORMP_ERR_CONFIG);
        }
    }
    /* Cross-field rules. */
    if (p->horizon_s / p->dt_s + 1.0 > (double)CORMP_MAX_SAMPLES + 1e-9) {
        return bad(bad_field, "dt_s", CORMP_ERR_CONFIG); /* too many samples for the scratch */
    }
    if (p->comfort_lon_full_mps2 >= p->comfort_lon_zero_mps2) {
        return bad(bad_field, "comfort_lon_zero_mps2", CORMP_ERR_CONFIG);
    }
    if (p->comfort_lat_full_mps2 >= p->comfort_lat_zero_mps2) {
        return bad(bad_field, "comfort_lat_zero_mps2", CORMP_ERR_CONFIG);
    }
    if (p->rss_brake_min_mps2 > p->rss_brake_max_mps2) {
        return bad(bad_field, "rss_brake_min_mps2", CORMP_ERR_CONFIG);
    }
    if (p->accel_mps2 > p->a_max_mps2) {
        return bad(bad_field, "accel_mps2", CORMP_ERR_CONFIG);
    }
    if (p->decel_mps2 > -p->a_min_mps2 || p->stop_decel_mps2 > -p->a_min_mps2) {
        return bad(bad_field, p->decel_mps2 > -p->a_min_mps2 ? "decel_mps2" : "stop_decel_mps2",
                   CORMP_ERR_CONFIG);
    }
    if (p->lc_abortable != 0.0 && p->lc_abortable != 1.0) {
        return bad(bad_field, "lc_abortable", CORMP_ERR_CONFIG); /* a yes or no */
    }
    if (p->a_min_mps2 >= 0.0) {
        return bad(bad_field, "a_min_mps2", CORMP_ERR_CONFIG);
    }
    if (p->jerk_min_mps3 >= 0.0) {
        return bad(bad_field, "jerk_min_mps3", CORMP_ERR_CONFIG);
    }
    if (!(p->state_acquired >= p->state_desired && p->state_desired >= p->state_threatened)) {
        return bad(bad_field, "state_desired", CORMP_ERR_CONFIG);
    }
    if (p->ap_policy >= CORMP_AP_COUNT) {
        return bad(bad_field, "ap_policy", CORMP_ERR_CONFIG);
    }
    if (p->profile >= CORMP_PROFILE_COUNT) {
        return bad(bad_field, "profile", CORMP_ERR_CONFIG);
    }
    if (p->profile == CORMP_PROFILE_CUSTOM) {
        double w[CORMP_N_RESOURCES];
        if (cormp_roc_weights(p->rank, w) != CORMP_OK) {
            return bad(bad_field, "rank", CORMP_ERR_CONFIG);
        }
    }
    return CORMP_OK;
}

cormp_status_t cormp_profile_rank(uint8_t profile, uint8_t rank[6])
{
    if (rank == NULL) {
        return CORMP_ERR_NULL;
    }
    if (profile >= CORMP_PROFILE_CUSTOM) {
        return CORMP_ERR_ENUM;
    }
    memcpy(rank, profile_rank[profile], CORMP_N_RESOURCES);
    return CORMP_OK;
}

cormp_status_t cormp_roc_weights(const uint8_t rank[6], double w[6])
{
    uint8_t seen[CORMP_N_RESOURCES + 1] = {0};
    int r;
    if (rank == NULL || w == NULL) {
        return CORMP_ERR_NULL;
    }
    for (r = 0; r < CORMP_N_RESOURCES; r++) {
        if (rank[r] < 1 || rank[r] > CORMP_N_RESOURCES || seen[rank[r]]) {
            return CORMP_ERR_RANGE;
        }
        seen[rank[r]] = 1;
    }
    for (r = 0; r < CORMP_N_RESOURCES; r++) {
        double sum = 0.0;
        int j;
        for (j = rank[r]; j <= CORMP_N_RESOURCES; j++) {
            sum += 1.0 / (double)j;
        }
        w[r] = sum / (double)CORMP_N_RESOURCES;
    }
    return CORMP_OK;
}
