/*
 * Name tables and the one-line explanation of a decision.
 */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

static const char *pick(const char *const *tab, int n, int i)
{
    return (i >= 0 && i < n) ? tab[i] : "unknown";
}

const char *cormp_maneuver_str(int m)
{
    static const char *const t[] = {"CLL", "CLR", "KLA", "KLS", "KLD", "STOP"};
    return pick(t, CORMP_N_MANEUVERS, m);
}

const char *cormp_resource_str(int r)
{
    static const char *const t[] = {"SAFETY", "COMFORT", "OBJECTIVE", "APRIORI", "ENERGY", "CROWDEDNESS"};
    return pick(t, CORMP_N_RESOURCES, r);
}

static const char *const profile_names[] = {"REGULAR", "AGGRESSIVE", "FUEL_EFFICIENT", "CUSTOM"};

const char *cormp_profile_str(int p)
{
    return pick(profile_names, CORMP_PROFILE_COUNT, p);
}

static int same_nocase(const char *a, const char *b)
{
    size_t i = 0;
    for (;;) {
        int ca = tolower((unsigned char)a[i]);
        int cb = tolower((unsigned char)b[i]);
        if (ca == '-') {
            ca = '_'; /* "fuel-efficient" == "fuel_efficient" */
        }
        if (ca != cb) {
            return 0;
        }
        if (ca == 0) {
            return 1;
        }
        if (++i >= 64) {
            return 0; /* no name is that long */
        }
    }
}

int cormp_profile_parse(const char *s)
{
    int i;
    if (s == NULL) {
        return -1;
    }
    for (i = 0; i < CORMP_PROFILE_COUNT; i++) {
        if (same_nocase(s, profile_names[i])) {
            return i;
        }
    }
    if (same_nocase(s, "fuel") || same_nocase(s, "fuel_efficient") || same_nocase(s, "eco")) {
        return CORMP_PROFILE_FUEL_EFFICIENT;
    }
    return -1;
}

const char *cormp_reject_str(int r)
{
    static const char *const t[] = {"none",      "input",       "no_lane",   "lane_type", "restricted",
                                    "solid_line", "dwell",      "committed", "speed_limit", "dynamics",
                                    "red_light", "amber_light", "crosswalk", "collision", "ttc",
                                    "numeric", "cut_in"};
    return pick(t, CORMP_REJ_COUNT, r);
}

const char *cormp_state_str(int s)
{
    static const char *const t[] = {"acquired", "desired", "threatened", "loss"};
    return pick(t, CORMP_S_COUNT, s);
}

const char *cormp_lat_mode_str(int m)
{
    static const char *const t[] = {"keep", "changing", "aborting"};
    return pick(t, CORMP_LAT_COUNT, m);
}

const char *cormp_fallback_str(int f)
{
    static const char *const t[] = {"none", "invalid_input", "none_feasible", "stale_input", "least_bad"};
    return pick(t, CORMP_FB_COUNT, f);
}

const char *cormp_status_str(cormp_status_t st)
{
    static const char *const t[] = {"ok",       "null",       "not_finite", "range",    "capacity",
                                    "enum",     "time",       "stale",      "missing",  "config",
                                    "decode",   "sequence",   "io",         "no_ego_lane", "duplicate"};
    int n = (int)(sizeof t / sizeof t[0]);
    int v = (int)st;
    /* range-check before negating: -INT32_MIN is not an int */
    if (v > 0 || v <= -n) {
        return "unknown";
    }
    return pick(t, n, -v);
}

/* Append with snprintf semantics, keeping track of the position. */
static void put(char *buf, int len, int *pos, const char *fmt, ...) __attribute__((format(printf, 4, 5)));

static void put(char *buf, int len, int *pos, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (*pos >= len - 1) {
        return;
    }
    va_start(ap, fmt);
    n = vsnprintf(buf + *pos, (size_t)(len - *pos), fmt, ap);
    va_end(ap);
    if (n < 0) {
        return;
    }
    *pos += n;
    if (*pos > len - 1) {
        *pos = len - 1;
    }
}

int cormp_explain(const cormp_output_t *out, char *buf, int len)
{
    int pos = 0;
    int m;
    const cormp_eval_t *e;
    if (buf == NULL || len <= 0) {
        return 0;
    }
    buf[0] = '\0';
    if (out == NULL) {
        return 0;
    }
    m = out->maneuver < CORMP_N_MANEUVERS ? out->maneuver : CORMP_M_STOP;
    e = &out->eval[m];
    if (out->fallback != CORMP_FB_NONE) {
        put(buf, len, &pos, "%s fallback (%s, status %s): %s %.1f m/s^2", cormp_maneuver_str(m),
            cormp_fallback_str(out->fallback), cormp_status_str((cormp_status_t)out->status),
            out->accel_cmd_mps2 < 0.0 ? "brake" : "accel", out->accel_cmd_mps2);
    } else {
        put(buf, len, &pos, "%s V=%.2f", cormp_maneuver_str(m), e->value);
        if (out->runner_up >= 0) {
            put(buf, len, &pos, " (%+.2f over %s)", out->margin, cormp_maneuver_str(out->runner_up));
        } else {
            put(buf, len, &pos, " (only feasible)");
        }
        put(buf, len, &pos, " lane %+d v=%.1f a=%.1f, %s:", (int)out->target_lane_rel, out->target_speed_mps,
            out->accel_cmd_mps2, cormp_lat_mode_str(out->lat_mode));
    }
    {
        int i, first = 1;
        for (i = 0; i < CORMP_N_MANEUVERS; i++) {
            const cormp_eval_t *x = &out->eval[i];
            if (x->feasible || x->reject == CORMP_REJ_INPUT) {
                continue;
            }
            put(buf, len, &pos, "%s %s rejected %s", first ? "" : ",", cormp_maneuver_str(i),
                cormp_reject_str(x->reject));
            if (x->reject == CORMP_REJ_TTC) {
                put(buf, len, &pos, " %.1fs", x->ttc_min_s);
            }
            first = 0;
        }
        if (out->fallback == CORMP_FB_NONE) {
            int r;
            put(buf, len, &pos, ";");
            for (r = 0; r < CORMP_N_RESOURCES; r++) {
                char name[16];
                size_t k;
                const char *src = cormp_resource_str(r);
                for (k = 0; k + 1 < sizeof name && src[k] != '\0'; k++) {
                    name[k] = (char)tolower((unsigned char)src[k]);
                }
                name[k] = '\0';
                put(buf, len, &pos, " %s %s %.2f", name, cormp_state_str(e->state[r]), e->mu[r]);
            }
        }
    }
    return pos;
}
