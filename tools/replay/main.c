/*
 * cormp-replay: command line.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"
#include "replay.h"
#ifdef CORMP_REPLAY_HAVE_CONFIG
#include "config.h"
#endif

static cormp_replay_t g_replay; /* the one instance: several MB, static */
static volatile sig_atomic_t g_stop;

/* SIGINT/SIGTERM end the replay after the current cycle, outputs written. */
static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void usage(FILE *f)
{
    fputs("usage: cormp-replay [options] LOG\n"
          "Replay an LCM event log open-loop through the cormp pipeline, detect the recorded\n"
          "driver's decisions and compare them with cormp's and the baselines' (MOBIL, SM1, utility).\n"
          "\n"
          "  -o, --out DIR        write out.lcmlog, cycles.jsonl, cycles.csv, summary.json, summary.txt\n"
          "                       into DIR (created if missing); without it only the summary is printed\n"
          "  -r, --rate HZ        planner cycle rate, 1..50 (default 10, or rate_hz of --config)\n"
          "  -s, --speed X        pace the replay to X times real time and publish inputs, MANEUVER and\n"
          "                       STATUS live on LCM (default: as fast as possible, nothing published)\n"
          "  -u, --lcm-url URL    LCM URL for --speed (default udpm://239.255.76.67:7667?ttl=0)\n"
          "  -p, --profile NAME   regular | aggressive | fuel-efficient (default regular)\n"
          "  -c, --config FILE    cormpd INI file: channel names, staleness limits, planner parameters\n"
          "  -w, --window S       agreement window before the driver's lane change (default 5 s)\n"
          "      --after S        proposals up to S after the change still match (default 1 s)\n"
          "      --hold S         a driver lane change counts once the new lane is kept S (default 1 s)\n"
          "      --max-gap S      skip the cycles of event gaps longer than S (default 60 s)\n"
          "  -q, --quiet          do not print the summary\n"
          "  -h, --help           this help;  -V, --version  the version\n"
          "\n"
          "SIGINT/SIGTERM end the replay after the current cycle; the outputs and summary are written.\n"
          "Exit status: 0 ok, 1 the log or the outputs could not be read or written, 2 bad options,\n"
          "3 interrupted.\n",
          f);
}

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !isfinite(v) || v < lo || v > hi) {
        return -1;
    }
    *out = v;
    return 0;
}

int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"out", required_argument, NULL, 'o'},    {"rate", required_argument, NULL, 'r'},
        {"speed", required_argument, NULL, 's'},  {"lcm-url", required_argument, NULL, 'u'},
        {"profile", required_argument, NULL, 'p'}, {"config", required_argument, NULL, 'c'},
        {"window", required_argument, NULL, 'w'}, {"after", required_argument, NULL, 'A'},
        {"hold", required_argument, NULL, 'H'},   {"max-gap", required_argument, NULL, 'G'},
        {"quiet", no_argument, NULL, 'q'},        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},      {NULL, 0, NULL, 0}};
    cormp_replay_opts_t o;
    cormp_replay_opts_default(&o);
    const char *config_path = NULL, *profile = NULL;
    double rate = -1.0;
    int quiet = 0;
    int c;
    /* Flags are collected first; the config file is applied before them. */
    double speed = -1.0, window = -1.0, after = -1.0, hold = -1.0, gap = -1.0;
    while ((c = getopt_long(argc, argv, "o:r:s:u:p:c:w:qhV", longopts, NULL)) != -1) {
        double *dst = NULL;
        double lo = 0.0, hi = 0.0;
        switch (c) {
        case 'o': o.out_dir = optarg; break;
        case 'r': dst = &rate; lo = 1.0; hi = 50.0; break;
        case 's': dst = &speed; lo = 1e-3; hi = 1e6; break;
        case 'u': o.lcm_url = optarg; break;
        case 'p': profile = optarg; break;
        case 'c': config_path = optarg; break;
        case 'w': dst = &window; lo = 0.0; hi = 600.0; break;
        case 'A': dst = &after; lo = 0.0; hi = 600.0; break;
        case 'H': dst = &hold; lo = 0.0; hi = 10.0; break;
        case 'G': dst = &gap; lo = 1.0; hi = 86400.0; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case 'V': printf("cormp-replay %s\n", CORMP_VERSION_STRING); return 0;
        default: usage(stderr); return 2;
        }
        if (dst != NULL && parse_num(optarg, lo, hi, dst) < 0) {
            fprintf(stderr, "cormp-replay: --%s: '%s' is not a number in [%g, %g]\n",
                    c == 'r' ? "rate" : c == 's' ? "speed" : c == 'w' ? "window" : c == 'A' ? "after"
                                                        : c == 'H' ? "hold" : "max-gap",
                    optarg, lo, hi);
            return 2;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "cormp-replay: expected exactly one LOG argument\n");
        usage(stderr);
        return 2;
    }
    o.log_path = argv[optind];

    if (config_path != NULL) {
#ifdef CORMP_REPLAY_HAVE_CONFIG
        static cormpd_config_t cfg;
        char err[512];
        cormpd_config_default(&cfg);
        if (cormpd_config_load(&cfg, config_path, err, sizeof err) != CORMP_OK ||
            cormpd_config_check(&cfg, err, sizeof err) != CORMP_OK) {
            fprintf(stderr, "cormp-replay: %s\n", err);
            return 2;
        }
        o.adcfg = cfg.adapter;
        o.params = cfg.params;
        o.rate_hz = cfg.params.rate_hz;
#else
        fprintf(stderr, "cormp-replay: built without the cormpd config reader; --config is unavailable\n");
        return 2;
#endif
    }
    if (profile != NULL) {
        int p = cormp_profile_parse(profile);
        if (p < 0 || p == CORMP_PROFILE_CUSTOM) {
            fprintf(stderr, "cormp-replay: --profile: unknown profile '%s' (regular, aggressive, fuel-efficient)\n",
                    profile);
            return 2;
        }
        o.params.profile = (uint8_t)p;
    }
    if (rate > 0.0) {
        o.rate_hz = rate;
    }
    if (speed > 0.0) {
        o.speed = speed;
    }
    if (window >= 0.0) {
        o.window_s = window;
    }
    if (after >= 0.0) {
        o.after_s = after;
    }
    if (hold >= 0.0) {
        o.dp.hold_s = hold;
    }
    if (gap > 0.0) {
        o.max_gap_s = gap;
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);
    o.stop = &g_stop;

    const char *err = NULL;
    cormp_status_t st = cormp_replay_run(&g_replay, &o, &err);
    if (st == CORMP_ERR_CONFIG || st == CORMP_ERR_NULL) {
        fprintf(stderr, "cormp-replay: %s\n", err != NULL ? err : "bad options");
        return 2;
    }
    if (!quiet) {
        cormp_out_summary_txt(stdout, &g_replay);
    }
    if (st != CORMP_OK) {
        fprintf(stderr, "cormp-replay: %s: %s\n", o.log_path, err != NULL ? err : cormp_status_str(st));
        return 1;
    }
    if (g_replay.res.interrupted) {
        fprintf(stderr, "cormp-replay: interrupted; the outputs cover the cycles replayed so far\n");
        return 3;
    }
    return 0;
}
