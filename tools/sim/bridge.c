/*
 * cormp simulator bridge (see bridge.h): adapter decode/validate -> world
 * snapshot -> cormp_step -> MANEUVER encode, the same sequence cormpd runs
 * on every tick, with the clock supplied by the simulator.
 */
#include "bridge.h"

#include <stddef.h>
#include <string.h>

#include "adapter.h"
#include "cormp/cormp.h"

static cormp_params_t g_params;
static cormp_ctx_t g_ctx;
static cormp_adapter_t g_ad;
static cormp_world_t g_world;
static cormp_output_t g_out;
static uint64_t g_cycles;
static uint64_t g_fallbacks;
static uint8_t g_have_out;

/* The tunable double fields of cormp_params_t, by name. */
typedef struct {
    const char *name;
    size_t offset;
} bridge_param_t;

#define BRIDGE_PARAM(f) { #f, offsetof(cormp_params_t, f) }
static const bridge_param_t k_params[] = {
    BRIDGE_PARAM(rate_hz),          BRIDGE_PARAM(horizon_s),        BRIDGE_PARAM(dt_s),
    BRIDGE_PARAM(ttc_min_s),        BRIDGE_PARAM(inflate_lon_m),    BRIDGE_PARAM(inflate_lat_m),
    BRIDGE_PARAM(time_gap_s),       BRIDGE_PARAM(standstill_gap_m), BRIDGE_PARAM(accel_mps2),
    BRIDGE_PARAM(decel_mps2),       BRIDGE_PARAM(stop_decel_mps2),  BRIDGE_PARAM(lc_duration_s),
    BRIDGE_PARAM(lc_dwell_s),       BRIDGE_PARAM(amber_decel_mps2), BRIDGE_PARAM(speed_tol_mps),
    BRIDGE_PARAM(hysteresis),       BRIDGE_PARAM(rss_response_s),   BRIDGE_PARAM(safe_lat_m),
    BRIDGE_PARAM(lc_timeout_factor), BRIDGE_PARAM(growth_lat_max_m), BRIDGE_PARAM(lc_abortable),
};
#define N_BRIDGE_PARAMS (sizeof k_params / sizeof k_params[0])

static int bridge_reset(void)
{
    cormp_adapter_config_t cfg;
    cormp_status_t st = cormp_init(&g_ctx, &g_params);
    if (st < 0) {
        return (int)st;
    }
    cormp_adapter_config_default(&cfg);
    st = cormp_adapter_init(&g_ad, &cfg);
    if (st < 0) {
        return (int)st;
    }
    cormp_world_clear(&g_world);
    memset(&g_out, 0, sizeof g_out);
    g_cycles = 0U;
    g_fallbacks = 0U;
    g_have_out = 0U;
    return 0;
}

int cormp_bridge_init(int profile, double rate_hz, double horizon_s)
{
    cormp_params_t p;
    cormp_params_default(&p);
    if (profile < 0 || profile >= (int)CORMP_PROFILE_CUSTOM) {
        return (int)CORMP_ERR_ENUM;
    }
    p.profile = (uint8_t)profile;
    if (cormp_profile_rank(p.profile, p.rank) < 0) {
        return (int)CORMP_ERR_ENUM;
    }
    if (rate_hz > 0.0) {
        p.rate_hz = rate_hz;
    }
    if (horizon_s > 0.0) {
        p.horizon_s = horizon_s;
    }
    if (cormp_params_validate(&p, NULL) < 0) {
        return (int)CORMP_ERR_CONFIG;
    }
    g_params = p;
    return bridge_reset();
}

int cormp_bridge_set_param(const char *name, double value)
{
    size_t i;
    cormp_params_t p = g_params;
    if (name == NULL) {
        return (int)CORMP_ERR_NULL;
    }
    for (i = 0U; i < N_BRIDGE_PARAMS; i++) {
        if (strcmp(k_params[i].name, name) == 0) {
            double *field = (double *)(void *)((unsigned char *)&p + k_params[i].offset);
            *field = value;
            if (cormp_params_validate(&p, NULL) < 0) {
                return (int)CORMP_ERR_CONFIG;
            }
            g_params = p;
            return bridge_reset();
        }
    }
    return (int)CORMP_ERR_CONFIG;
}

int cormp_bridge_handle(int ch, const void *data, int len, int64_t now_us)
{
    if (data == NULL) {
        return (int)CORMP_ERR_NULL;
    }
    return (int)cormp_adapter_handle(&g_ad, ch, data, len, now_us);
}

int cormp_bridge_step(int64_t now_us, void *out, int cap)
{
    cormp_maneuver_meta_t meta;
    cormp_status_t st;
    memset(&meta, 0, sizeof meta);
    if (out == NULL) {
        return (int)CORMP_ERR_NULL;
    }
    if (g_have_out != 0U && now_us <= g_out.now_us) {
        return (int)CORMP_ERR_TIME;
    }
    st = cormp_adapter_build_world(&g_ad, now_us, &g_world, &meta.stale_mask, meta.age_us);
    if (st == CORMP_OK) {
        /* An invalid snapshot still fills g_out with the fallback; the
         * status travels in the message (g_out.status). */
        cormp_status_t step_st = cormp_step(&g_ctx, &g_world, now_us, &g_out);
        if (step_st < 0 && g_out.fallback == (uint8_t)CORMP_FB_NONE) {
            cormp_fallback(&g_ctx, now_us, (uint8_t)CORMP_FB_INVALID_INPUT, &g_out);
            g_out.status = (int32_t)step_st;
        }
    } else {
        cormp_fallback(&g_ctx, now_us, cormp_adapter_fallback_of(st), &g_out);
        g_out.status = (int32_t)st;
    }
    g_have_out = 1U;
    g_cycles++;
    if (g_out.fallback != (uint8_t)CORMP_FB_NONE) {
        g_fallbacks++;
    }
    meta.now_us = now_us;
    meta.engaged = 1U;
    meta.compute_us = 0; /* deterministic: the simulator's clock is not the wall clock */
    return cormp_adapter_encode_maneuver(&g_ad, &g_out, &meta, out, cap);
}

int cormp_bridge_explain(char *buf, int len)
{
    if (buf == NULL || len <= 0) {
        return (int)CORMP_ERR_NULL;
    }
    if (g_have_out == 0U) {
        buf[0] = '\0';
        return 0;
    }
    return cormp_explain(&g_out, buf, len);
}

uint64_t cormp_bridge_received(int ch)
{
    return cormp_adapter_received(&g_ad, ch);
}

uint64_t cormp_bridge_rejected(int ch)
{
    return cormp_adapter_rejected(&g_ad, ch, -1);
}

uint64_t cormp_bridge_cycles(void)
{
    return g_cycles;
}

uint64_t cormp_bridge_fallbacks(void)
{
    return g_fallbacks;
}
