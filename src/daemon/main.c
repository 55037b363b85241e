/*
 * cormpd: command line, signals, and the one static daemon instance.
 *
 * Exit status: 0 after SIGINT/SIGTERM (or a good --check-config), 2 for a
 * bad command line or configuration, 1 when LCM cannot start.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "config.h"
#include "daemon.h"

#define MAX_KEYS 128
#define OPT_KEY_BASE 1000

enum { OPT_CONFIG = 'c', OPT_HELP = 'h', OPT_VERSION = 'V', OPT_CHECK = 500, OPT_RATE, OPT_HORIZON, OPT_PRINT };

static cormpd_t g_daemon;
static cormpd_config_t g_cfg;
static volatile sig_atomic_t g_stop = 0;

static char g_optname[MAX_KEYS][64];
static struct option g_opts[MAX_KEYS + 8];

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* One --flag per config key: the key with '_' as '-'. */
static void build_options(void)
{
    int i, n = cormpd_config_n_keys(), k = 0;
    static const struct option fixed[] = {
        {"config", required_argument, NULL, OPT_CONFIG},
        {"check-config", required_argument, NULL, OPT_CHECK},
        {"print-config", no_argument, NULL, OPT_PRINT},
        {"rate", required_argument, NULL, OPT_RATE},
        {"horizon", required_argument, NULL, OPT_HORIZON},
        {"help", no_argument, NULL, OPT_HELP},
        {"version", no_argument, NULL, OPT_VERSION},
    };
    for (i = 0; i < (int)(sizeof fixed / sizeof fixed[0]); i++) {
        g_opts[k++] = fixed[i];
    }
    for (i = 0; i < n && i < MAX_KEYS; i++) {
        const char *key = cormpd_config_key(i)->key;
        size_t j, len = strlen(key);
        if (len >= sizeof g_optname[i]) {
            len = sizeof g_optname[i] - 1; /* not reached: keys are under 60 characters (tests/daemon) */
        }
        for (j = 0; j < len; j++) {
            char ch = key[j];
            if (ch == '_') {
                ch = '-';
            }
            g_optname[i][j] = ch;
        }
        g_optname[i][len] = '\0';
        g_opts[k].name = g_optname[i];
        g_opts[k].has_arg = required_argument;
        g_opts[k].flag = NULL;
        g_opts[k].val = OPT_KEY_BASE + i;
        k++;
    }
    memset(&g_opts[k], 0, sizeof g_opts[k]);
}

static void usage(FILE *f)
{
    int i, n = cormpd_config_n_keys();
    const char *sec = "";
    fprintf(f,
            "usage: cormpd [--config FILE] [--KEY VALUE ...]\n"
            "       cormpd --check-config FILE [--KEY VALUE ...]\n"
            "\n"
            "The COR-MP maneuver planner daemon: reads perception from LCM, publishes one\n"
            "MANEUVER per cycle and STATUS at 1 Hz. Settings: defaults < FILE < flags.\n"
            "\n"
            "  -c, --config FILE        read an INI file ([lcm] [inputs] [daemon] [planner])\n"
            "      --check-config FILE  check FILE (and flags), print the effective configuration, exit\n"
            "      --print-config       print the effective configuration before starting\n"
            "      --rate HZ            same as --rate-hz\n"
            "      --horizon S          same as --horizon-s\n"
            "  -h, --help               this help\n"
            "  -V, --version            version\n");
    for (i = 0; i < n; i++) {
        const cormpd_key_info_t *k = cormpd_config_key(i);
        if (strcmp(sec, k->section) != 0) {
            sec = k->section;
            fprintf(f, "\n[%s]\n", sec);
        }
        fprintf(f, "      --%-24s %s\n", g_optname[i], k->help);
    }
    fprintf(f,
            "\nudpm needs a multicast route; on a machine without a network:\n"
            "  ip link set lo up && ip route add 224.0.0.0/4 dev lo\n");
}

/* Apply the flags that set keys (second pass over argv). */
static int apply_flags(int argc, char **argv)
{
    char err[256];
    int opt;
    optind = 0;
    while ((opt = getopt_long(argc, argv, "c:hV", g_opts, NULL)) != -1) {
        const char *key = NULL;
        if (opt >= OPT_KEY_BASE) {
            key = cormpd_config_key(opt - OPT_KEY_BASE)->key;
        } else if (opt == OPT_RATE) {
            key = "rate_hz";
        } else if (opt == OPT_HORIZON) {
            key = "horizon_s";
        } else {
            /* an action or the config file: the first pass handled it */
        }
        if (key != NULL && cormpd_config_set(&g_cfg, NULL, key, optarg, err, sizeof err) != CORMP_OK) {
            fprintf(stderr, "cormpd: command line: %s\n", err);
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *config_path = NULL, *check_path = NULL;
    char err[512];
    struct sigaction sa;
    int opt, print = 0;
    cormp_status_t st;

    build_options();
    cormpd_config_default(&g_cfg);

    /* First pass: the actions and the config file; errors in flags too. */
    opterr = 1;
    while ((opt = getopt_long(argc, argv, "c:hV", g_opts, NULL)) != -1) {
        switch (opt) {
        case OPT_CONFIG:
            config_path = optarg;
            break;
        case OPT_CHECK:
            check_path = optarg;
            break;
        case OPT_PRINT:
            print = 1;
            break;
        case OPT_HELP:
            usage(stdout);
            return 0;
        case OPT_VERSION:
            printf("cormpd %s\n", CORMP_VERSION_STRING);
            return 0;
        case '?':
            fprintf(stderr, "cormpd: try --help\n");
            return 2;
        default:
            break;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "cormpd: unexpected argument '%s' (try --help)\n", argv[optind]);
        return 2;
    }
    if (check_path != NULL) {
        config_path = check_path;
    }
    if (config_path != NULL && cormpd_config_load(&g_cfg, config_path, err, sizeof err) != CORMP_OK) {
        fprintf(stderr, "cormpd: %s\n", err);
        return 2;
    }
    if (apply_flags(argc, argv) != 0) {
        return 2;
    }
    if (cormpd_config_check(&g_cfg, err, sizeof err) != CORMP_OK) {
        fprintf(stderr, "cormpd: %s%s%s\n", config_path != NULL ? config_path : "", config_path != NULL ? ": " : "",
                err);
        return 2;
    }
    if (check_path != NULL) {
        cormpd_config_print(&g_cfg, stdout);
        fprintf(stderr, "cormpd: %s: configuration ok\n", check_path);
        return 0;
    }
    if (print) {
        cormpd_config_print(&g_cfg, stdout);
        fflush(stdout);
    }

    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: the sleep returns at once */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    (void)signal(SIGPIPE, SIG_IGN); /* cannot fail for a valid signal number */

    /* Before LCM starts, so that its receive thread inherits the policy. */
    if (g_cfg.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        fprintf(stderr, "cormpd: lock_memory: mlockall failed: %s (needs CAP_IPC_LOCK or a higher "
                        "RLIMIT_MEMLOCK; or set lock_memory = false)\n", strerror(errno));
        return 1;
    }
    if (g_cfg.rt_priority > 0) {
        struct sched_param sp;
        memset(&sp, 0, sizeof sp);
        sp.sched_priority = g_cfg.rt_priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
            fprintf(stderr, "cormpd: rt_priority %d: SCHED_FIFO refused: %s (needs CAP_SYS_NICE, e.g. systemd "
                            "CPUSchedulingPolicy=fifo; or set rt_priority = 0)\n", g_cfg.rt_priority, strerror(errno));
            return 1;
        }
    }
    st = cormpd_open(&g_daemon, &g_cfg, err, sizeof err);
    if (st != CORMP_OK) {
        fprintf(stderr, "cormpd: %s\n", err);
        return st == CORMP_ERR_IO ? 1 : 2;
    }
    fprintf(stderr, "cormpd %s: %g Hz on %s, profile %s, MANEUVER on %s, STATUS on %s\n", CORMP_VERSION_STRING,
            g_cfg.params.rate_hz, g_cfg.url, cormp_profile_str(g_cfg.params.profile), g_cfg.adapter.out_maneuver,
            g_cfg.adapter.out_status);

    cormpd_run(&g_daemon, &g_stop);

    fprintf(stderr,
            "cormpd: stopped after %lld cycles, %lld fallbacks, %lld overruns (%lld re-based), %lld LCM errors, "
            "%lld publish errors, %lld commands (%lld refused)\n",
            (long long)g_daemon.cycles, (long long)g_daemon.fallbacks, (long long)g_daemon.overruns,
            (long long)g_daemon.rebases, (long long)g_daemon.lcm_errors, (long long)g_daemon.publish_errors,
            (long long)g_daemon.commands, (long long)g_daemon.commands_rejected);
    cormpd_close(&g_daemon);
    return 0;
}
