/*
 * cormpd configuration: see config.h. Only runs at start-up, before the
 * loop; nothing here allocates (inih parses on its stack).
 */
#define _POSIX_C_SOURCE 200809L
#include "config.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ini.h>

typedef enum {
    K_DOUBLE,   /* a double field of cormp_params_t */
    K_RATE,     /* params.rate_hz, [1, 50] */
    K_PROFILE,  /* params.profile, by name or number */
    K_RANK,     /* params.rank, "1,2,3,4,5,6" */
    K_AP,       /* params.ap_policy: keep_right | current */
    K_URL,
    K_QUEUE,
    K_ENGAGED,
    K_RT_PRIO,
    K_LOCK_MEM,
    K_CHANNEL,  /* adapter.name[arg] */
    K_OUT_MANEUVER,
    K_OUT_STATUS,
    K_STALE_MS, /* adapter.stale_us[arg] */
    K_REQUIRE,  /* adapter.required[arg] */
    K_FUTURE_MS
} kind_t;

typedef struct {
    cormpd_key_info_t info;
    kind_t kind;
    size_t off; /* K_DOUBLE: offset in cormp_params_t */
    int arg;    /* channel index */
} cfg_key_t;

#define PD(name, help) {{"planner", #name, (help)}, K_DOUBLE, offsetof(cormp_params_t, name), 0}

static const cfg_key_t k_keys[] = {
    {{"lcm", "url", "LCM provider URL (default " CORMPD_DEFAULT_URL ")"}, K_URL, 0, 0},
    {{"lcm", "queue_capacity", "LCM receive queue per channel, messages [1, 100000] (default 1000)"},
     K_QUEUE, 0, 0},
    {{"lcm", "channel_ego", "ego input channel (default CORMP_EGO)"}, K_CHANNEL, 0, CORMP_CH_EGO},
    {{"lcm", "channel_objects", "objects input channel (default CORMP_OBJECTS)"}, K_CHANNEL, 0,
     CORMP_CH_OBJECTS},
    {{"lcm", "channel_road", "road input channel (default CORMP_ROAD)"}, K_CHANNEL, 0, CORMP_CH_ROAD},
    {{"lcm", "channel_signals", "signals input channel (default CORMP_SIGNALS)"}, K_CHANNEL, 0,
     CORMP_CH_SIGNALS},
    {{"lcm", "channel_route", "route input channel (default CORMP_ROUTE)"}, K_CHANNEL, 0, CORMP_CH_ROUTE},
    {{"lcm", "channel_command", "command input channel (default CORMP_COMMAND)"}, K_CHANNEL, 0,
     CORMP_CH_COMMAND},
    {{"lcm", "channel_maneuver", "decision output channel (default CORMP_MANEUVER)"}, K_OUT_MANEUVER, 0, 0},
    {{"lcm", "channel_status", "1 Hz status output channel (default CORMP_STATUS)"}, K_OUT_STATUS, 0, 0},

    {{"inputs", "stale_ego_ms", "max age of ego data, ms, 0 = no limit (default 300)"}, K_STALE_MS, 0,
     CORMP_CH_EGO},
    {{"inputs", "stale_objects_ms", "max age of the object list, ms (default 300)"}, K_STALE_MS, 0,
     CORMP_CH_OBJECTS},
    {{"inputs", "stale_road_ms", "max age of the road, ms (default 300)"}, K_STALE_MS, 0, CORMP_CH_ROAD},
    {{"inputs", "stale_signals_ms", "max age of signals, ms (default 500)"}, K_STALE_MS, 0, CORMP_CH_SIGNALS},
    {{"inputs", "stale_route_ms", "max age of the route, ms (default 0: no limit)"}, K_STALE_MS, 0,
     CORMP_CH_ROUTE},
    {{"inputs", "stale_command_ms", "max age of a command, ms (default 0)"}, K_STALE_MS, 0, CORMP_CH_COMMAND},
    {{"inputs", "require_ego", "missing/stale ego forces the fallback (default true)"}, K_REQUIRE, 0,
     CORMP_CH_EGO},
    {{"inputs", "require_objects", "(default true)"}, K_REQUIRE, 0, CORMP_CH_OBJECTS},
    {{"inputs", "require_road", "(default true)"}, K_REQUIRE, 0, CORMP_CH_ROAD},
    {{"inputs", "require_signals", "(default false)"}, K_REQUIRE, 0, CORMP_CH_SIGNALS},
    {{"inputs", "require_route", "(default false)"}, K_REQUIRE, 0, CORMP_CH_ROUTE},
    {{"inputs", "require_command", "(default false)"}, K_REQUIRE, 0, CORMP_CH_COMMAND},
    {{"inputs", "max_future_ms", "reject input utimes this far ahead of the clock, ms (default 1000)"},
     K_FUTURE_MS, 0, 0},

    {{"daemon", "rate_hz", "planning rate, Hz [1, 50] (default 10)"}, K_RATE, 0, 0},
    {{"daemon", "start_engaged", "engaged at start (default false)"}, K_ENGAGED, 0, 0},
    {{"daemon", "rt_priority", "SCHED_FIFO priority 1..99 for the planning loop, 0 = off (default 0; needs "
                               "CAP_SYS_NICE)"},
     K_RT_PRIO, 0, 0},
    {{"daemon", "lock_memory", "mlockall() all pages before the loop (default false; needs CAP_IPC_LOCK)"},
     K_LOCK_MEM, 0, 0},

    {{"planner", "profile", "regular | aggressive | fuel_efficient | custom (default regular)"}, K_PROFILE,
     0, 0},
    {{"planner", "rank", "custom ranking: rank per resource (safety, comfort, objective, apriori, energy, "
                         "crowdedness), a permutation of 1..6, e.g. 1,2,3,4,5,6"},
     K_RANK, 0, 0},
    {{"planner", "ap_policy", "a-priori lane without a route: keep_right | current (default keep_right)"}, K_AP,
     0, 0},
    PD(horizon_s, "prediction horizon, s [3, 5]"),
    PD(dt_s, "prediction step, s (0, 0.5]"),
    PD(ttc_min_s, "hard TTC limit, s"),
    PD(inflate_lon_m, "footprint inflation, each end, m"),
    PD(inflate_lat_m, "footprint inflation, each side, m"),
    PD(min_exist_prob, "objects below this existence probability are ignored"),
    PD(sigma_k, "footprints grow by sigma_k * pos_std_m"),
    PD(growth_mps, "footprints grow by growth_mps * t"),
    PD(growth_lat_max_m, "the lateral part of that growth is at most this, m"),
    PD(rss_response_s, "RSS response time, s"),
    PD(rss_accel_max_mps2, "RSS max acceleration during response, m/s^2"),
    PD(rss_brake_min_mps2, "RSS min braking of the rear vehicle, m/s^2"),
    PD(rss_brake_max_mps2, "RSS max braking of the front vehicle, m/s^2"),
    PD(safe_lat_m, "lateral clearance for full lateral safety, m"),
    PD(time_gap_s, "desired time gap to a lead vehicle, s"),
    PD(standstill_gap_m, "gap kept to a stopped lead or obstacle, m"),
    PD(comfort_lon_full_mps2, "comfort mu = 1 at or below this longitudinal accel, m/s^2"),
    PD(comfort_lon_zero_mps2, "comfort mu = 0 at or above, m/s^2"),
    PD(comfort_lat_full_mps2, "lateral accel for full comfort, m/s^2"),
    PD(comfort_lat_zero_mps2, "lateral accel for zero comfort, m/s^2"),
    PD(accel_mps2, "KLA acceleration, m/s^2"),
    PD(decel_mps2, "KLD deceleration (positive), m/s^2"),
    PD(stop_decel_mps2, "comfortable stop deceleration, m/s^2"),
    PD(a_min_mps2, "hard lower acceleration bound, m/s^2"),
    PD(a_max_mps2, "hard upper acceleration bound, m/s^2"),
    PD(jerk_min_mps3, "hard lower jerk bound, m/s^3"),
    PD(jerk_max_mps3, "hard upper jerk bound, m/s^3"),
    PD(lc_duration_s, "lane change duration, s [3, 6]"),
    PD(lc_dwell_s, "min time between lateral decisions, s"),
    PD(lc_timeout_factor, "a lane change the ego does not follow expires after this * lc_duration_s"),
    PD(lc_abortable, "1: the vehicle can abort a lane change it has begun; 0: it completes every change"),
    PD(amber_decel_mps2, "on amber, stop if it needs at most this, m/s^2"),
    PD(speed_tol_mps, "allowed overshoot of the speed limit, m/s"),
    PD(mass_kg, "vehicle mass for the energy resource, kg"),
    PD(ap_lanes_zero, "a-priori mu = 0 this many lane widths off"),
    PD(ap_urgent_m, "route distance under which the a-priori pull doubles, m"),
    PD(ap_pass_margin_mps, "keep right except to pass a lane this much slower than the best, m/s"),
    PD(crowd_ahead_m, "crowdedness window ahead, m"),
    PD(crowd_behind_m, "crowdedness window behind, m"),
    PD(crowd_ref, "weighted count at which crowdedness mu = 0"),
    PD(state_acquired, "mu >= this: acquired"),
    PD(state_desired, "mu >= this: desired"),
    PD(state_threatened, "mu >= this: threatened, else loss"),
    PD(tie_eps, "profits within this are ties"),
    PD(hysteresis, "a new lateral decision must beat the current one by this"),
};

#define N_KEYS ((int)(sizeof k_keys / sizeof k_keys[0]))

int cormpd_config_n_keys(void)
{
    return N_KEYS;
}

const cormpd_key_info_t *cormpd_config_key(int i)
{
    return (i >= 0 && i < N_KEYS) ? &k_keys[i].info : NULL;
}

/* Every caller has checked strlen(src) < cap: nothing is ever cut. */
static void copy_str(char *dst, size_t cap, const char *src)
{
    (void)snprintf(dst, cap, "%s", src);
}

void cormpd_config_default(cormpd_config_t *c)
{
    memset(c, 0, sizeof *c);
    copy_str(c->url, sizeof c->url, CORMPD_DEFAULT_URL); /* a literal that fits */
    c->queue_capacity = 1000;
    c->start_engaged = 0;
    cormp_adapter_config_default(&c->adapter);
    cormp_params_default(&c->params);
}

/* printf-like: the compiler checks every caller's format against its
 * arguments (and the format passed on to vsnprintf is no longer a
 * non-literal to -Wformat-nonliteral). */
static cormp_status_t fail(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static cormp_status_t fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (err == NULL || errlen == 0) {
        return CORMP_ERR_CONFIG;
    }
    va_start(ap, fmt);
    /* A diagnostic cut at errlen still says what is wrong. The NOLINT: a
     * false positive of clang-tidy 14 when one run analyses this file twice
     * (it is compiled for cormpd and for the config fuzz harness, two
     * compile-database entries): the second pass no longer recognises
     * va_start. Each entry alone is clean. */
    (void)vsnprintf(err, errlen, fmt, ap); // NOLINT(clang-analyzer-valist.Uninitialized)
    va_end(ap);
    return CORMP_ERR_CONFIG;
}

/* A whole-string finite number. */
static int parse_double(const char *s, double *out)
{
    char *end = NULL;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(v)) {
        return 0;
    }
    while (*end == ' ' || *end == '\t') {
        end++;
    }
    if (*end != '\0') {
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_long(const char *s, long *out)
{
    char *end = NULL;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || errno == ERANGE) {
        return 0;
    }
    while (*end == ' ' || *end == '\t') {
        end++;
    }
    if (*end != '\0') {
        return 0;
    }
    *out = v;
    return 1;
}

/* An integer key: a whole number within [lo, hi], else an error naming the key. */
static cormp_status_t set_int(const char *key, const char *value, long lo, long hi, int *dst, char *err,
                              size_t errlen)
{
    long l;
    if (!parse_long(value, &l)) {
        return fail(err, errlen, "%s: '%s' is not an integer", key, value);
    }
    if (l < lo || l > hi) {
        return fail(err, errlen, "%s: %ld is out of range [%ld, %ld]", key, l, lo, hi);
    }
    *dst = (int)l;
    return CORMP_OK;
}

static int parse_bool(const char *s, uint8_t *out)
{
    static const char *const yes[] = {"1", "true", "yes", "on"};
    static const char *const no[] = {"0", "false", "no", "off"};
    int i;
    for (i = 0; i < 4; i++) {
        if (strcasecmp(s, yes[i]) == 0) {
            *out = 1;
            return 1;
        }
        if (strcasecmp(s, no[i]) == 0) {
            *out = 0;
            return 1;
        }
    }
    return 0;
}

/* "1,2,3,4,5,6": six integers 1..6 separated by commas or spaces. */
static int parse_rank(const char *s, uint8_t rank[CORMP_N_RESOURCES])
{
    const char *p = s;
    int i, seen = 0;
    for (i = 0; i < CORMP_N_RESOURCES; i++) {
        char *end = NULL;
        long v;
        while (*p == ' ' || *p == ',' || *p == '\t') {
            p++;
        }
        errno = 0;
        v = strtol(p, &end, 10);
        if (end == p || errno == ERANGE || v < 1 || v > CORMP_N_RESOURCES || (seen & (1 << (v - 1)))) {
            return 0;
        }
        seen |= 1 << (v - 1);
        rank[i] = (uint8_t)v;
        p = end;
    }
    while (*p == ' ' || *p == '\t') {
        p++;
    }
    return *p == '\0';
}

static int parse_profile(const char *s, uint8_t *out)
{
    long v;
    int p = cormp_profile_parse(s);
    if (p < 0 && strcasecmp(s, "fuel-efficient") == 0) {
        p = cormp_profile_parse("fuel_efficient");
    }
    if (p < 0 && parse_long(s, &v) && v >= 0 && v < CORMP_PROFILE_COUNT) {
        p = (int)v;
    }
    if (p < 0 || p >= CORMP_PROFILE_COUNT) {
        return 0;
    }
    *out = (uint8_t)p;
    return 1;
}

/* Channel names go into an LCM subscription; keep them to characters that
 * read the same as a regular expression and as a literal. */
static int channel_name_ok(const char *s)
{
    size_t i, n = strlen(s);
    if (n == 0 || n >= CORMP_CHANNEL_NAME_MAX) {
        return 0;
    }
    for (i = 0; i < n; i++) {
        char ch = s[i];
        if (!((ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' ||
              ch == '-' || ch == '/' || ch == ':')) {
            return 0;
        }
    }
    return 1;
}

/* An LCM URL has no spaces; ';' after "= " would read back as a comment and a
 * line longer than the INI reader's would be cut, so both are refused here
 * rather than printed by --check-config in a form that does not load. */
typedef char url_fits_one_ini_line[(sizeof "url = " + CORMPD_URL_LEN_MAX + 1 < INI_MAX_LINE &&
                                    CORMPD_URL_LEN_MAX < CORMPD_URL_MAX)
                                       ? 1
                                       : -1];

static int url_ok(const char *s)
{
    size_t i, n = strlen(s);
    if (n == 0 || n > CORMPD_URL_LEN_MAX || s[0] == ';') {
        return 0;
    }
    for (i = 0; i < n; i++) {
        if (s[i] < '!' || s[i] > '~') {
            return 0;
        }
    }
    return 1;
}

static const cfg_key_t *find_key(const char *section, const char *key)
{
    int i;
    for (i = 0; i < N_KEYS; i++) {
        if (strcmp(k_keys[i].info.key, key) == 0 &&
            (section == NULL || strcmp(k_keys[i].info.section, section) == 0)) {
            return &k_keys[i];
        }
    }
    return NULL;
}

cormp_status_t cormpd_config_set(cormpd_config_t *c, const char *section, const char *key, const char *value,
                                 char *err, size_t errlen)
{
    const cfg_key_t *k;
    double d;
    uint8_t b;

    if (c == NULL || key == NULL || value == NULL) {
        return fail(err, errlen, "missing key or value");
    }
    k = find_key(section, key);
    if (k == NULL) {
        if (section != NULL && find_key(NULL, key) != NULL) {
            return fail(err, errlen, "key '%s' belongs in [%s], not [%s]", key, find_key(NULL, key)->info.section,
                        section);
        }
        if (section != NULL) {
            return fail(err, errlen, "unknown key '%s' in [%s]", key, section);
        }
        return fail(err, errlen, "unknown key '%s'", key);
    }
    switch (k->kind) {
    case K_DOUBLE:
        if (!parse_double(value, &d)) {
            return fail(err, errlen, "%s: '%s' is not a finite number", key, value);
        }
        memcpy((char *)&c->params + k->off, &d, sizeof d);
        return CORMP_OK;
    case K_RATE:
        if (!parse_double(value, &d)) {
            return fail(err, errlen, "%s: '%s' is not a finite number", key, value);
        }
        if (d < 1.0 || d > 50.0) {
            return fail(err, errlen, "%s: %s is out of range [1, 50]", key, value);
        }
        c->params.rate_hz = d;
        return CORMP_OK;
    case K_PROFILE:
        if (!parse_profile(value, &c->params.profile)) {
            return fail(err, errlen, "%s: '%s' is not one of regular, aggressive, fuel_efficient, custom", key,
                        value);
        }
        return CORMP_OK;
    case K_RANK:
        if (!parse_rank(value, c->params.rank)) {
            return fail(err, errlen, "%s: '%s' is not a permutation of 1..6 (six numbers)", key, value);
        }
        return CORMP_OK;
    case K_AP:
        if (strcasecmp(value, "keep_right") == 0 || strcasecmp(value, "keep-right") == 0) {
            c->params.ap_policy = CORMP_AP_KEEP_RIGHT;
        } else if (strcasecmp(value, "current") == 0) {
            c->params.ap_policy = CORMP_AP_CURRENT;
        } else {
            return fail(err, errlen, "%s: '%s' is not one of keep_right, current", key, value);
        }
        return CORMP_OK;
    case K_URL:
        if (!url_ok(value)) {
            return fail(err, errlen,
                        "%s: '%.40s' must be 1 to %d printable characters without spaces, not starting with ';'",
                        key, value, CORMPD_URL_LEN_MAX);
        }
        copy_str(c->url, sizeof c->url, value);
        return CORMP_OK;
    case K_QUEUE:
        return set_int(key, value, 1, 100000, &c->queue_capacity, err, errlen);
    case K_ENGAGED:
        if (!parse_bool(value, &c->start_engaged)) {
            return fail(err, errlen, "%s: '%s' is not true or false", key, value);
        }
        return CORMP_OK;
    case K_RT_PRIO:
        return set_int(key, value, 0, 99, &c->rt_priority, err, errlen);
    case K_LOCK_MEM:
        if (!parse_bool(value, &c->lock_memory)) {
            return fail(err, errlen, "%s: '%s' is not true or false", key, value);
        }
        return CORMP_OK;
    case K_CHANNEL:
    case K_OUT_MANEUVER:
    case K_OUT_STATUS:
        if (!channel_name_ok(value)) {
            return fail(err, errlen, "%s: '%s' must be 1..%d characters of A-Z a-z 0-9 _ - / :", key, value,
                        CORMP_CHANNEL_NAME_MAX - 1);
        }
        if (k->kind == K_CHANNEL) {
            copy_str(c->adapter.name[k->arg], CORMP_CHANNEL_NAME_MAX, value);
        } else if (k->kind == K_OUT_MANEUVER) {
            copy_str(c->adapter.out_maneuver, CORMP_CHANNEL_NAME_MAX, value);
        } else {
            copy_str(c->adapter.out_status, CORMP_CHANNEL_NAME_MAX, value);
        }
        return CORMP_OK;
    case K_STALE_MS:
    case K_FUTURE_MS:
        if (!parse_double(value, &d)) {
            return fail(err, errlen, "%s: '%s' is not a finite number", key, value);
        }
        if (d < 0.0 || d > 60000.0) {
            return fail(err, errlen, "%s: %s is out of range [0, 60000] ms", key, value);
        }
        if (k->kind == K_STALE_MS) {
            c->adapter.stale_us[k->arg] = (int64_t)llround(d * 1000.0);
        } else {
            c->adapter.max_future_us = (int64_t)llround(d * 1000.0);
        }
        return CORMP_OK;
    case K_REQUIRE:
        if (!parse_bool(value, &b)) {
            return fail(err, errlen, "%s: '%s' is not true or false", key, value);
        }
        c->adapter.required[k->arg] = b;
        return CORMP_OK;
    default:
        /* every kind_t is handled above: only a corrupt key table gets here */
        return fail(err, errlen, "internal: key '%s' has no kind", key);
    }
}

typedef struct {
    cormpd_config_t *c;
    char msg[256];
    int failed;
} load_ctx_t;

static int on_ini(void *user, const char *section, const char *name, const char *value)
{
    load_ctx_t *lc = (load_ctx_t *)user;
    if (lc->failed) {
        return 0; /* keep the first error; inih reports its line */
    }
    if (section == NULL || section[0] == '\0') {
        /* diagnostics: a message cut at its buffer still names the problem */
        (void)snprintf(lc->msg, sizeof lc->msg, "key '%s' outside a [section]", name);
        lc->failed = 1;
        return 0;
    }
    if (strcmp(section, "lcm") != 0 && strcmp(section, "inputs") != 0 && strcmp(section, "daemon") != 0 &&
        strcmp(section, "planner") != 0) {
        (void)snprintf(lc->msg, sizeof lc->msg, "unknown section [%s] (sections: lcm, inputs, daemon, planner)",
                       section);
        lc->failed = 1;
        return 0;
    }
    if (cormpd_config_set(lc->c, section, name, value, lc->msg, sizeof lc->msg) != CORMP_OK) {
        lc->failed = 1;
        return 0;
    }
    return 1;
}

cormp_status_t cormpd_config_load(cormpd_config_t *c, const char *path, char *err, size_t errlen)
{
    static load_ctx_t lc;
    struct stat sb;
    FILE *f;
    int fd, r, read_error;
    memset(&lc, 0, sizeof lc);
    lc.c = c;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer (cormpd would
     * hang at start-up); for the regular file read below it changes nothing */
    fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return fail(err, errlen, "%s: cannot open: %s", path, strerror(errno));
    }
    /* open() opens a directory, a FIFO or a device too; only a regular file
     * is a config (fstat on the descriptor read: no race with a rename) */
    if (fstat(fd, &sb) != 0) {
        int e = errno;
        (void)close(fd);
        return fail(err, errlen, "%s: cannot stat: %s", path, strerror(e));
    }
    if (!S_ISREG(sb.st_mode)) {
        (void)close(fd);
        if (S_ISDIR(sb.st_mode)) {
            return fail(err, errlen, "%s: is a directory, not a config file", path);
        }
        return fail(err, errlen, "%s: not a regular file (a FIFO, device or socket is no config file)", path);
    }
    f = fdopen(fd, "r");
    if (f == NULL) {
        int e = errno;
        (void)close(fd);
        return fail(err, errlen, "%s: cannot open: %s", path, strerror(e));
    }
    r = ini_parse_file(f, on_ini, &lc);
    read_error = ferror(f);
    (void)fclose(f); /* read only: everything it can report, ferror() did */
    if (read_error) {
        return fail(err, errlen, "%s: read error", path);
    }
    if (r == -2) {
        return fail(err, errlen, "%s: out of memory while parsing", path);
    }
    if (r > 0) {
        if (lc.failed) {
            return fail(err, errlen, "%s:%d: %s", path, r, lc.msg);
        }
        return fail(err, errlen, "%s:%d: syntax error (expected [section] or key = value)", path, r);
    }
    return CORMP_OK;
}

cormp_status_t cormpd_config_check(const cormpd_config_t *c, char *err, size_t errlen)
{
    const char *bad = NULL;
    cormp_status_t st = cormp_params_validate(&c->params, &bad);
    if (st != CORMP_OK) {
        return fail(err, errlen, "planner parameter '%s' is invalid (%s)", bad != NULL ? bad : "?",
                    cormp_status_str(st));
    }
    if (c->params.rate_hz < 1.0 || c->params.rate_hz > 50.0) {
        return fail(err, errlen, "rate_hz %g is out of range [1, 50]", c->params.rate_hz);
    }
    bad = NULL;
    st = cormp_adapter_config_validate(&c->adapter, &bad);
    if (st != CORMP_OK) {
        return fail(err, errlen, "'%s' is invalid (channel names must be distinct and non-empty)",
                    bad != NULL ? bad : "?");
    }
    return CORMP_OK;
}

static const char *bool_str(int b)
{
    return b ? "true" : "false";
}

void cormpd_config_print(const cormpd_config_t *c, void *file)
{
    FILE *f = (FILE *)file;
    int i;
    const char *sec = "";
    for (i = 0; i < N_KEYS; i++) {
        const cfg_key_t *k = &k_keys[i];
        double d;
        if (strcmp(sec, k->info.section) != 0) {
            sec = k->info.section;
            fprintf(f, "%s[%s]\n", i == 0 ? "" : "\n", sec);
        }
        fprintf(f, "%s = ", k->info.key);
        switch (k->kind) {
        case K_DOUBLE:
            memcpy(&d, (const char *)&c->params + k->off, sizeof d);
            fprintf(f, "%.15g\n", d);
            break;
        case K_RATE:
            fprintf(f, "%.15g\n", c->params.rate_hz);
            break;
        case K_PROFILE:
            fprintf(f, "%s\n", cormp_profile_str(c->params.profile));
            break;
        case K_RANK:
            fprintf(f, "%d,%d,%d,%d,%d,%d\n", c->params.rank[0], c->params.rank[1], c->params.rank[2],
                    c->params.rank[3], c->params.rank[4], c->params.rank[5]);
            break;
        case K_AP:
            fprintf(f, "%s\n", c->params.ap_policy == CORMP_AP_CURRENT ? "current" : "keep_right");
            break;
        case K_URL:
            fprintf(f, "%s\n", c->url);
            break;
        case K_QUEUE:
            fprintf(f, "%d\n", c->queue_capacity);
            break;
        case K_ENGAGED:
            fprintf(f, "%s\n", bool_str(c->start_engaged));
            break;
        case K_RT_PRIO:
            fprintf(f, "%d\n", c->rt_priority);
            break;
        case K_LOCK_MEM:
            fprintf(f, "%s\n", bool_str(c->lock_memory));
            break;
        case K_CHANNEL:
            fprintf(f, "%s\n", c->adapter.name[k->arg]);
            break;
        case K_OUT_MANEUVER:
            fprintf(f, "%s\n", c->adapter.out_maneuver);
            break;
        case K_OUT_STATUS:
            fprintf(f, "%s\n", c->adapter.out_status);
            break;
        case K_STALE_MS:
            fprintf(f, "%.15g\n", (double)c->adapter.stale_us[k->arg] / 1000.0);
            break;
        case K_REQUIRE:
            fprintf(f, "%s\n", bool_str(c->adapter.required[k->arg]));
            break;
        case K_FUTURE_MS:
            fprintf(f, "%.15g\n", (double)c->adapter.max_future_us / 1000.0);
            break;
        default:
            /* every kind_t is handled above: a corrupt key table shows as ? */
            fprintf(f, "?\n");
            break;
        }
    }
}
