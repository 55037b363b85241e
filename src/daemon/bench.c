/*
 * cormpd-bench: run the real cormpd over udpm on loopback with a perception
 * publisher at 20 Hz and measure, per planning rate:
 *   - tick-to-received: from a tick's start (MANEUVER.utime, wall clock)
 *     to this subscriber holding the MANEUVER (p50, p99, max)
 *   - the age of the newest perception frame at each tick (objects, ego)
 *   - tick jitter: |interval between ticks - period| (p50, p99, max)
 *   - the cycle's compute time as cormpd reports it
 *   - cormpd's RSS (VmRSS) over the run
 *
 *   cormpd-bench [--cormpd PATH] [--url URL] [--seconds S] [--rates 10,20]
 *                [--objects N] [--prefix "valgrind --log-file=vg.txt"]
 *                [--daemon-args "--rt-priority 50 --lock-memory true"]
 *
 * Needs a multicast route; on a machine without a network, as root:
 *   unshare -n sh -c 'ip link set lo up; ip route add 224.0.0.0/4 dev lo; cormpd-bench'
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "adapter.h"

#define MAX_SAMPLES 40000
#define MAX_RSS 2000
#define MAX_ARGS 32
#define MAX_RATES 16
#define PUB_PERIOD_US 50000

typedef struct {
    int64_t v[MAX_SAMPLES];
    int n;
} series_t;

static series_t s_latency, s_age_obj, s_age_ego, s_jitter, s_compute;
static int64_t s_rss_kb[MAX_RSS];
static int n_rss;
static int64_t g_last_utime = -1;
static int64_t g_period_us;
static int64_t g_measure_from;
static long g_n_man, g_n_fallback, g_n_status;
static long g_fb_reason[CORMP_FB_COUNT];
static long g_decision[CORMP_N_MANEUVERS];
static int64_t g_overruns;
static cormp_maneuver_msg_t g_man;
static cormp_status_msg_t g_status;

static uint8_t buf[CORMP_MSG_MAX_BYTES];
static cormp_ego_msg_t ego;
static cormp_objects_msg_t objs;
static cormp_road_msg_t road;

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void add(series_t *s, int64_t v)
{
    if (s->n < MAX_SAMPLES) {
        s->v[s->n++] = v;
    }
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static int64_t pct(const series_t *s, double p)
{
    int i;
    if (s->n == 0) {
        return 0;
    }
    i = (int)(p / 100.0 * (double)(s->n - 1) + 0.5);
    return s->v[i];
}

static void print_series(const char *name, series_t *s)
{
    qsort(s->v, (size_t)s->n, sizeof s->v[0], cmp_i64);
    printf("  %-34s n %5d  p50 %8.3f  p99 %8.3f  max %8.3f ms\n", name, s->n, (double)pct(s, 50) / 1000.0,
           (double)pct(s, 99) / 1000.0, s->n > 0 ? (double)s->v[s->n - 1] / 1000.0 : 0.0);
}

static void on_maneuver(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    int64_t now = wall_us();
    (void)ch;
    (void)u;
    if (cormp_adapter_decode_maneuver(rb->data, (int)rb->data_size, &g_man) != CORMP_OK) {
        return;
    }
    if (g_man.utime >= g_measure_from) {
        g_n_man++;
        g_n_fallback += g_man.fallback != 0;
        if (g_man.fallback >= 0 && g_man.fallback < CORMP_FB_COUNT) {
            g_fb_reason[g_man.fallback]++;
        }
        if (g_man.maneuver >= 0 && g_man.maneuver < CORMP_N_MANEUVERS) {
            g_decision[g_man.maneuver]++;
        }
        add(&s_latency, now - g_man.utime);
        add(&s_age_obj, g_man.input_age_us[CORMP_CH_OBJECTS]);
        add(&s_age_ego, g_man.input_age_us[CORMP_CH_EGO]);
        add(&s_compute, g_man.compute_us);
        if (g_last_utime >= g_measure_from) {
            int64_t d = g_man.utime - g_last_utime - g_period_us;
            add(&s_jitter, d < 0 ? -d : d);
        }
    }
    g_last_utime = g_man.utime;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (cormp_adapter_decode_status(rb->data, (int)rb->data_size, &g_status) == CORMP_OK) {
        g_n_status++;
        g_overruns = g_status.overruns;
    }
}

/* Copy a command-line value into a buffer; 0 (with a message) if it does
 * not fit: a cut path or argument list would run something else. */
static int copy_fits(char *dst, size_t cap, const char *src, const char *what)
{
    size_t n = strlen(src);
    if (n >= cap) {
        fprintf(stderr, "cormpd-bench: %s is longer than %zu characters\n", what, cap - 1);
        dst[0] = '\0';
        return 0;
    }
    memcpy(dst, src, n + 1);
    return 1;
}

/* A whole-string integer in [lo, hi]. */
static int parse_int(const char *s, long lo, long hi, int *out)
{
    char *end = NULL;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
        return 0;
    }
    *out = (int)v;
    return 1;
}

/* A whole-string finite number in [lo, hi]. */
static int parse_double(const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !(v >= lo && v <= hi)) {
        return 0;
    }
    *out = v;
    return 1;
}

static int64_t rss_kb(pid_t pid)
{
    char path[64], line[256];
    int64_t kb = -1;
    FILE *f;
    (void)snprintf(path, sizeof path, "/proc/%d/status", (int)pid); /* an int fits in 64 */
    f = fopen(path, "r");
    if (f == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, "VmRSS:", 6) == 0) {
            kb = strtoll(line + 6, NULL, 10);
        }
    }
    (void)fclose(f); /* read only */
    return kb;
}

static void publish(lcm_t *lcm, int n_obj, int64_t seq)
{
    int64_t t = wall_us();
    int i, n;
    memset(&ego, 0, sizeof ego);
    ego.utime = t;
    ego.seq = seq;
    ego.speed_mps = 25.0;
    ego.length_m = 4.5;
    ego.width_m = 1.8;
    n = cormp_ego_msg_t_encode(buf, 0, (int)sizeof buf, &ego);
    lcm_publish(lcm, "CORMP_EGO", buf, (unsigned)n);

    memset(&road, 0, sizeof road);
    road.utime = t;
    road.seq = seq;
    road.n_lane = 3;
    for (i = 0; i < 3; i++) {
        cormp_lane_msg_t *l = &road.lane[i];
        l->id = 10 + i;
        l->rel_index = (int8_t)(i - 1);
        l->c[0] = 3.5 * (i - 1);
        l->x_start_m = -100.0;
        l->x_end_m = 400.0;
        l->width_m = 3.5;
        l->mark_left = (int8_t)(i == 2 ? 4 : 1);
        l->mark_right = (int8_t)(i == 0 ? 4 : 1);
        l->speed_limit_mps = 33.0;
    }
    n = cormp_road_msg_t_encode(buf, 0, (int)sizeof buf, &road);
    lcm_publish(lcm, "CORMP_ROAD", buf, (unsigned)n);

    memset(&objs, 0, sizeof objs);
    objs.utime = t;
    objs.seq = seq;
    objs.n_obj = (int16_t)n_obj;
    for (i = 0; i < n_obj; i++) {
        cormp_object_msg_t *o = &objs.obj[i];
        o->id = 100 + i;
        o->cls = 1;
        /* traffic in all three lanes, ahead and behind, never on the ego:
         * slots 25 m apart from 30 m behind to 120 m ahead, 1 m of motion */
        int slot = i / 3;
        int pair = slot / 2; /* integer: two slots per 40 m */
        double x = -30.0 - 25.0 * (double)(slot % 2) + (double)pair * 40.0 + 0.2 * (double)(seq % 5);
        o->x_m = (x > -12.0 && x < 12.0) ? x + 30.0 : x;
        o->y_m = 3.5 * (i % 3 - 1);
        o->vx_mps = 22.0 + (double)(i % 4);
        o->length_m = 4.5;
        o->width_m = 1.8;
        o->exist_prob = 0.95;
        o->pos_std_m = 0.3;
    }
    n = cormp_objects_msg_t_encode(buf, 0, (int)sizeof buf, &objs);
    lcm_publish(lcm, "CORMP_OBJECTS", buf, (unsigned)n);
}

static pid_t spawn(char *const argv[])
{
    pid_t pid = fork();
    if (pid == 0) {
        execvp(argv[0], argv);
        fprintf(stderr, "cormpd-bench: cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    return pid;
}

static int run_rate(const char *cormpd, const char *url, const char *prefix, const char *daemon_args, double rate,
                    int seconds, int n_obj)
{
    char rate_s[32], *args[MAX_ARGS], prefix_copy[512], extra_copy[512];
    int nargs = 0, status = 0, i;
    lcm_t *lcm;
    pid_t pid;
    int64_t start, end, next_pub, next_rss, seq = 0;
    struct pollfd pfd;

    memset(&s_latency, 0, sizeof s_latency);
    memset(&s_age_obj, 0, sizeof s_age_obj);
    memset(&s_age_ego, 0, sizeof s_age_ego);
    memset(&s_jitter, 0, sizeof s_jitter);
    memset(&s_compute, 0, sizeof s_compute);
    n_rss = 0;
    g_last_utime = -1;
    g_n_man = g_n_fallback = g_n_status = 0;
    memset(g_fb_reason, 0, sizeof g_fb_reason);
    memset(g_decision, 0, sizeof g_decision);
    g_overruns = 0;
    g_period_us = (int64_t)(1e6 / rate + 0.5);

    lcm = lcm_create(url);
    if (lcm == NULL) {
        fprintf(stderr, "cormpd-bench: cannot start LCM on '%s'. udpm needs a multicast route:\n"
                        "  unshare -n sh -c 'ip link set lo up; ip route add 224.0.0.0/4 dev lo; cormpd-bench'\n",
                url);
        return 1;
    }
    lcm_subscribe(lcm, "CORMP_MANEUVER", on_maneuver, NULL);
    lcm_subscribe(lcm, "CORMP_STATUS", on_status, NULL);

    if (prefix != NULL) {
        char *tok, *save = NULL;
        if (!copy_fits(prefix_copy, sizeof prefix_copy, prefix, "--prefix")) {
            lcm_destroy(lcm);
            return 1;
        }
        for (tok = strtok_r(prefix_copy, " ", &save); tok != NULL && nargs < MAX_ARGS - 8;
             tok = strtok_r(NULL, " ", &save)) {
            args[nargs++] = tok;
        }
    }
    (void)snprintf(rate_s, sizeof rate_s, "%g", rate); /* %g of a number in [1, 50] fits in 32 */
    args[nargs++] = (char *)cormpd;
    args[nargs++] = (char *)"--url";
    args[nargs++] = (char *)url;
    args[nargs++] = (char *)"--rate";
    args[nargs++] = rate_s;
    if (daemon_args != NULL) {
        char *tok, *save = NULL;
        if (!copy_fits(extra_copy, sizeof extra_copy, daemon_args, "--daemon-args")) {
            lcm_destroy(lcm);
            return 1;
        }
        for (tok = strtok_r(extra_copy, " ", &save); tok != NULL && nargs < MAX_ARGS - 1;
             tok = strtok_r(NULL, " ", &save)) {
            args[nargs++] = tok;
        }
    }
    args[nargs] = NULL;
    pid = spawn(args);

    start = wall_us();
    g_measure_from = start + 2000000; /* 2 s warm-up (start, first frames) */
    end = g_measure_from + (int64_t)seconds * 1000000;
    next_pub = start;
    next_rss = g_measure_from;
    pfd.fd = lcm_get_fileno(lcm);
    pfd.events = POLLIN;
    for (;;) {
        int64_t now = wall_us(), wake;
        if (now >= end) {
            break;
        }
        if (now >= next_pub) {
            publish(lcm, n_obj, ++seq);
            next_pub += PUB_PERIOD_US;
        }
        if (now >= next_rss && n_rss < MAX_RSS) {
            s_rss_kb[n_rss++] = rss_kb(pid);
            next_rss += 500000;
        }
        wake = next_pub < next_rss ? next_pub : next_rss;
        if (poll(&pfd, 1, (int)((wake - now) / 1000) + 1) > 0) {
            lcm_handle(lcm);
        }
    }
    kill(pid, SIGTERM);
    for (i = 0; i < 300 && waitpid(pid, &status, WNOHANG) != pid; i++) {
        struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    if (i == 300) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
    }
    lcm_destroy(lcm);

    printf("\ncormpd at %g Hz%s%s, perception publisher at 20 Hz (%d objects, 3 lanes), %d s measured on %s\n",
           rate, daemon_args != NULL ? " " : "", daemon_args != NULL ? daemon_args : "", n_obj, seconds, url);
    printf("  MANEUVER received %ld (expected %ld), fallbacks %ld, STATUS %ld, overruns %lld, exit status %d\n",
           g_n_man, (long)((double)seconds * rate), g_n_fallback, g_n_status, (long long)g_overruns,
           WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    printf("  decisions:");
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        printf(" %s %ld", cormp_maneuver_str(i), g_decision[i]);
    }
    printf("; fallbacks by reason:");
    for (i = 1; i < CORMP_FB_COUNT; i++) {
        printf(" %s %ld", cormp_fallback_str(i), g_fb_reason[i]);
    }
    printf("\n");
    print_series("tick start -> MANEUVER received", &s_latency);
    print_series("tick jitter |interval - period|", &s_jitter);
    print_series("age of newest objects frame", &s_age_obj);
    print_series("age of newest ego frame", &s_age_ego);
    print_series("cycle compute (cormpd's own)", &s_compute);
    if (n_rss > 0) {
        int64_t lo = s_rss_kb[0], hi = s_rss_kb[0];
        for (i = 1; i < n_rss; i++) {
            lo = s_rss_kb[i] < lo ? s_rss_kb[i] : lo;
            hi = s_rss_kb[i] > hi ? s_rss_kb[i] : hi;
        }
        printf("  cormpd VmRSS: first %lld kB, last %lld kB, min %lld, max %lld (%d samples)\n",
               (long long)s_rss_kb[0], (long long)s_rss_kb[n_rss - 1], (long long)lo, (long long)hi, n_rss);
        printf("  cormpd VmRSS every 5 s (kB):");
        for (i = 0; i < n_rss; i += 10) {
            printf(" %lld", (long long)s_rss_kb[i]);
        }
        printf("\n");
    }
    return (WIFEXITED(status) && WEXITSTATUS(status) == 0) ? 0 : 1;
}

static void default_cormpd(char *out, size_t cap)
{
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    char *slash;
    if (n <= 0) {
        (void)copy_fits(out, cap, "cormpd", "cormpd path");
        return;
    }
    self[n] = '\0';
    slash = strrchr(self, '/');
    if (slash != NULL) {
        *slash = '\0';
    }
    if (snprintf(out, cap, "%s/cormpd", self) >= (int)cap) {
        (void)copy_fits(out, cap, "cormpd", "cormpd path"); /* its folder is too long: look it up in PATH */
    }
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"cormpd", required_argument, NULL, 'd'}, {"url", required_argument, NULL, 'u'},
        {"seconds", required_argument, NULL, 's'}, {"rates", required_argument, NULL, 'r'},
        {"objects", required_argument, NULL, 'o'}, {"prefix", required_argument, NULL, 'p'}, {"daemon-args", required_argument, NULL, 'a'},
        {"help", no_argument, NULL, 'h'},         {NULL, 0, NULL, 0},
    };
    char cormpd[PATH_MAX + 16], rates[128];
    const char *url = "udpm://239.255.76.67:7890?ttl=0&recv_buf_size=4194304", *prefix = NULL;
    const char *daemon_args = NULL;
    int seconds = 10, n_obj = 16, opt, rc = 0, n_rates = 0, i;
    double rate[MAX_RATES];
    char *tok, *save = NULL;

    default_cormpd(cormpd, sizeof cormpd);
    (void)copy_fits(rates, sizeof rates, "10,20", "--rates");
    while ((opt = getopt_long(argc, argv, "d:u:s:r:o:p:a:h", opts, NULL)) != -1) {
        switch (opt) {
        case 'd':
            if (!copy_fits(cormpd, sizeof cormpd, optarg, "--cormpd")) {
                return 2;
            }
            break;
        case 'u':
            url = optarg;
            break;
        case 's':
            if (!parse_int(optarg, 1, 600, &seconds)) {
                fprintf(stderr, "cormpd-bench: --seconds '%s' is not an integer in 1..600\n", optarg);
                return 2;
            }
            break;
        case 'r':
            if (!copy_fits(rates, sizeof rates, optarg, "--rates")) {
                return 2;
            }
            break;
        case 'o':
            if (!parse_int(optarg, 0, CORMP_MAX_OBJECTS, &n_obj)) {
                fprintf(stderr, "cormpd-bench: --objects '%s' is not an integer in 0..%d\n", optarg,
                        CORMP_MAX_OBJECTS);
                return 2;
            }
            break;
        case 'p':
            prefix = optarg;
            break;
        case 'a':
            daemon_args = optarg;
            break;
        default:
            printf("usage: cormpd-bench [--cormpd PATH] [--url URL] [--seconds S] [--rates 10,20] "
                   "[--objects N] [--prefix CMD] [--daemon-args ARGS]\n");
            return opt == 'h' ? 0 : 2;
        }
    }
    if (seconds < 1 || seconds > 600 || n_obj < 0 || n_obj > CORMP_MAX_OBJECTS) {
        fprintf(stderr, "cormpd-bench: --seconds 1..600, --objects 0..%d\n", CORMP_MAX_OBJECTS);
        return 2;
    }
    (void)signal(SIGPIPE, SIG_IGN); /* cannot fail for a valid signal number */
    /* every rate checked before the first run */
    for (tok = strtok_r(rates, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        if (n_rates >= MAX_RATES || !parse_double(tok, 1.0, 50.0, &rate[n_rates])) {
            fprintf(stderr, "cormpd-bench: rate '%s' is not a number in [1, 50] (at most %d rates)\n", tok,
                    MAX_RATES);
            return 2;
        }
        n_rates++;
    }
    for (i = 0; i < n_rates; i++) {
        rc |= run_rate(cormpd, url, prefix, daemon_args, rate[i], seconds, n_obj);
    }
    return rc;
}
