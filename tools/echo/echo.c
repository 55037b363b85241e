/*
 * cormp-echo: print cormp's MANEUVER and STATUS messages readably, live from
 * LCM or from an LCM log file (what one would otherwise open lcm-spy for).
 *
 *   cormp-echo                              live, default URL
 *   cormp-echo --url 'udpm://...?ttl=0'     live, other bus
 *   cormp-echo --log run.lcmlog [--brief]   from a log
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "adapter.h"
#include "cormp/cormp.h"

typedef struct {
    char maneuver_ch[CORMP_CHANNEL_NAME_MAX];
    char status_ch[CORMP_CHANNEL_NAME_MAX];
    int brief;
    long max_count;
    long count;
    long bad;
} echo_t;

static echo_t g;
static cormp_maneuver_msg_t g_man;
static cormp_status_msg_t g_st;
static cormp_output_t g_out;
static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void print_time(int64_t us)
{
    printf("%lld.%06lld", (long long)(us / 1000000), (long long)(us % 1000000));
}

static void print_mask(int mask)
{
    int ch, any = 0;
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        if (mask & (1 << ch)) {
            printf("%s%s", any ? "," : "", cormp_channel_str(ch));
            any = 1;
        }
    }
    if (!any) {
        printf("-");
    }
}

static void print_maneuver(const cormp_maneuver_msg_t *m)
{
    char why[512];
    int i, k;

    cormp_adapter_maneuver_to_output(m, &g_out);
    (void)cormp_explain(&g_out, why, (int)sizeof why);
    printf("MANEUVER seq %lld cycle %lld t ", (long long)m->seq, (long long)m->cycle);
    print_time(m->utime);
    printf("  %s", cormp_maneuver_str(m->maneuver));
    if (m->fallback != 0) {
        printf(" FALLBACK %s (%s) stale ", cormp_fallback_str(m->fallback),
               cormp_status_str((cormp_status_t)m->status));
        print_mask(m->stale_mask);
    }
    printf("  profile %s %s\n", cormp_profile_str(m->profile), m->engaged ? "engaged" : "disengaged");
    if (g.brief) {
        return;
    }
    printf("  why: %s\n", why);
    printf("  target lane %+d (id %d) speed %.2f m/s accel %.2f m/s^2 margin %.3f runner-up %s lat %s ap-lane %+d"
           " interacting %d\n",
           m->target_lane_rel, m->target_lane_id, m->target_speed_mps, m->accel_cmd_mps2, m->margin,
           m->runner_up >= 0 ? cormp_maneuver_str(m->runner_up) : "-", cormp_lat_mode_str(m->lat_mode),
           m->ap_lane_rel, m->n_interacting);
    printf("  weights");
    for (k = 0; k < CORMP_N_RESOURCES; k++) {
        printf(" %s %.3f", cormp_resource_str(k), m->weights[k]);
    }
    printf("\n");
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        const cormp_maneuver_eval_msg_t *e = &m->eval[i];
        printf("  %c %-4s ", i == m->maneuver ? '*' : ' ', cormp_maneuver_str(i));
        if (!e->feasible) {
            printf("rejected: %s\n", cormp_reject_str(e->reject));
            continue;
        }
        printf("V %.3f  mu", e->value);
        for (k = 0; k < CORMP_N_RESOURCES; k++) {
            printf(" %.2f(%c)", e->mu[k], cormp_state_str(e->state[k])[0]);
        }
        printf("  ttc %.1f s gap %.1f m v %.2f a %.2f lane %+d\n", e->ttc_min_s, e->min_gap_m,
               e->target_speed_mps, e->accel_mps2, e->target_lane_rel);
    }
    printf("  input age ms:");
    for (k = 0; k < CORMP_N_CHANNELS; k++) {
        if (m->input_age_us[k] < 0) {
            printf(" %s never", cormp_channel_str(k));
        } else {
            printf(" %s %.1f", cormp_channel_str(k), (double)m->input_age_us[k] / 1000.0);
        }
    }
    printf("  stale ");
    print_mask(m->stale_mask);
    printf("  compute %d us\n", m->compute_us);
}

static void print_status(const cormp_status_msg_t *s)
{
    static const char *const health[] = {"ok", "degraded", "error"};
    int ch, r;
    printf("STATUS seq %lld t ", (long long)s->seq);
    print_time(s->utime);
    printf("  health %s  %s  profile %s  cycles %lld fallbacks %lld (last %s) overruns %lld  cycle us "
           "min/median/max %d/%d/%d  stale ",
           (s->health >= 0 && s->health <= 2) ? health[s->health] : "?", s->engaged ? "engaged" : "disengaged",
           cormp_profile_str(s->profile), (long long)s->cycles, (long long)s->fallbacks,
           cormp_fallback_str(s->last_fallback), (long long)s->overruns, s->cycle_us_min, s->cycle_us_median,
           s->cycle_us_max);
    print_mask(s->stale_mask);
    printf("\n");
    if (g.brief) {
        return;
    }
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        printf("  %-8s received %lld rejected %lld", cormp_channel_str(ch), (long long)s->received[ch],
               (long long)s->rejected[ch]);
        for (r = 0; r < CORMP_N_RX_REASONS && r < CORMP_STATUS_MSG_T_N_REASONS; r++) {
            if (s->rejected_by_reason[ch][r] != 0) {
                printf(" %s %lld", cormp_rx_reason_str(r), (long long)s->rejected_by_reason[ch][r]);
            }
        }
        printf("\n");
    }
}

static void on_bytes(const char *channel, const void *data, int len)
{
    if (strcmp(channel, g.maneuver_ch) == 0) {
        if (cormp_adapter_decode_maneuver(data, len, &g_man) != CORMP_OK) {
            printf("%s: %d bytes that are not a cormp MANEUVER message\n", channel, len);
            g.bad++;
            return;
        }
        print_maneuver(&g_man);
    } else if (strcmp(channel, g.status_ch) == 0) {
        if (cormp_adapter_decode_status(data, len, &g_st) != CORMP_OK) {
            printf("%s: %d bytes that are not a cormp STATUS message\n", channel, len);
            g.bad++;
            return;
        }
        print_status(&g_st);
    } else {
        return;
    }
    fflush(stdout);
    g.count++;
    if (g.max_count > 0 && g.count >= g.max_count) {
        g_stop = 1;
    }
}

static void on_lcm(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)user;
    on_bytes(channel, rbuf->data, rbuf->data_size > (uint32_t)CORMP_MSG_MAX_BYTES ? CORMP_MSG_MAX_BYTES + 1
                                                                                   : (int)rbuf->data_size);
}

static int run_live(const char *url)
{
    lcm_t *lcm = lcm_create(url);
    struct pollfd pfd;
    if (lcm == NULL) {
        fprintf(stderr,
                "cormp-echo: cannot start LCM on '%s' (udpm needs a multicast route: "
                "ip link set lo up && ip route add 224.0.0.0/4 dev lo)\n",
                url);
        return 1;
    }
    if (lcm_subscribe(lcm, g.maneuver_ch, on_lcm, NULL) == NULL || lcm_subscribe(lcm, g.status_ch, on_lcm, NULL) == NULL) {
        fprintf(stderr, "cormp-echo: cannot subscribe on '%s'\n", url);
        lcm_destroy(lcm);
        return 1;
    }
    pfd.fd = lcm_get_fileno(lcm);
    pfd.events = POLLIN;
    while (!g_stop) {
        int r = poll(&pfd, 1, 200);
        if (r > 0 && lcm_handle(lcm) != 0) {
            fprintf(stderr, "cormp-echo: LCM receive error\n");
            lcm_destroy(lcm);
            return 1;
        }
    }
    lcm_destroy(lcm);
    return 0;
}

static int run_log(const char *path)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    if (log == NULL) {
        fprintf(stderr, "cormp-echo: cannot open log '%s'\n", path);
        return 1;
    }
    while (!g_stop && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
        on_bytes(ev->channel, ev->data, ev->datalen > CORMP_MSG_MAX_BYTES ? CORMP_MSG_MAX_BYTES + 1 : (int)ev->datalen);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: cormp-echo [--url URL | --log FILE] [--maneuver-channel CH] [--status-channel CH]\n"
               "                  [--brief] [--count N]\n"
               "Print cormp MANEUVER (decision, why, each maneuver's feasibility or rejecting rule, mu, V)\n"
               "and STATUS (health, counters per channel and reason) messages.\n"
               "  --url URL     live from LCM (default udpm://239.255.76.67:7667?ttl=0)\n"
               "  --log FILE    from an LCM log file\n"
               "  --brief       one line per message\n"
               "  --count N     stop after N messages\n");
}

/* A channel name that fits its buffer; a cut name would match another
 * channel, so a longer one is an error. */
static int set_channel(char dst[CORMP_CHANNEL_NAME_MAX], const char *name)
{
    size_t n = strlen(name);
    if (n == 0 || n >= CORMP_CHANNEL_NAME_MAX) {
        fprintf(stderr, "cormp-echo: channel name '%s' must be 1..%d characters\n", name,
                CORMP_CHANNEL_NAME_MAX - 1);
        return 0;
    }
    memcpy(dst, name, n + 1);
    return 1;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"url", required_argument, NULL, 'u'},      {"log", required_argument, NULL, 'l'},
        {"maneuver-channel", required_argument, NULL, 'm'}, {"status-channel", required_argument, NULL, 's'},
        {"brief", no_argument, NULL, 'b'},          {"count", required_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},           {NULL, 0, NULL, 0},
    };
    const char *url = "udpm://239.255.76.67:7667?ttl=0", *log = NULL;
    struct sigaction sa;
    int opt, rc;

    (void)set_channel(g.maneuver_ch, "CORMP_MANEUVER");
    (void)set_channel(g.status_ch, "CORMP_STATUS");
    while ((opt = getopt_long(argc, argv, "u:l:m:s:bn:h", opts, NULL)) != -1) {
        switch (opt) {
        case 'u':
            url = optarg;
            break;
        case 'l':
            log = optarg;
            break;
        case 'm':
            if (!set_channel(g.maneuver_ch, optarg)) {
                return 2;
            }
            break;
        case 's':
            if (!set_channel(g.status_ch, optarg)) {
                return 2;
            }
            break;
        case 'b':
            g.brief = 1;
            break;
        case 'n': {
            char *end = NULL;
            errno = 0;
            g.max_count = strtol(optarg, &end, 10);
            if (end == optarg || *end != '\0' || errno == ERANGE || g.max_count < 0) {
                fprintf(stderr, "cormp-echo: --count '%s' is not a whole number >= 0\n", optarg);
                return 2;
            }
            break;
        }
        case 'h':
            usage(stdout);
            return 0;
        default:
            usage(stderr);
            return 2;
        }
    }
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    rc = log != NULL ? run_log(log) : run_live(url);
    return rc != 0 ? rc : (g.bad > 0 ? 3 : 0);
}
