/*
 * cormp-replay-bench: replay throughput on a generated drive.
 *
 * Writes a deterministic synthetic drive (default 45 minutes at 10 Hz with
 * 32 objects on a 3-lane highway, a lane change every 60 s), then replays it
 * with the outputs off and on and prints cycles per second and times real
 * time for each. One thread: the figure is for one core.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "replay.h"
#include "synth.h"

static cormp_replay_t g_replay;
static cormp_eventlog_reader_t g_rd;
static cormp_adapter_t g_ad;
static cormp_world_t g_world;

static double now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* A whole-string number, integer or not: 0 if s is not one (atof would
 * give 0 for "abc" and 45 for "45min"); the ranges are checked after. */
static int parse_num(const char *s, double *out)
{
    char *end = NULL;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_count(const char *s, int *out)
{
    char *end = NULL;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < INT_MIN || v > INT_MAX) {
        return 0;
    }
    *out = (int)v;
    return 1;
}

static void usage(FILE *f)
{
    fputs("usage: cormp-replay-bench [options]\n"
          "  --minutes M    length of the generated drive (default 45)\n"
          "  --objects N    objects per message, 0..64 (default 32)\n"
          "  --rate HZ      message and cycle rate (default 10)\n"
          "  --dir DIR      where the drive and the outputs are written (default $TMPDIR or /tmp)\n"
          "  --repeat K     replays per mode, the best is reported (default 3)\n"
          "  --keep         keep the generated files\n",
          f);
}

static int run_one(const cormp_replay_opts_t *o, double *secs)
{
    const char *err = NULL;
    double t0 = now_s();
    cormp_status_t st = cormp_replay_run(&g_replay, o, &err);
    *secs = now_s() - t0;
    if (st != CORMP_OK) {
        fprintf(stderr, "cormp-replay-bench: replay failed: %s\n", err != NULL ? err : cormp_status_str(st));
        return -1;
    }
    return 0;
}

/* The log player's own share: read, decode and validate every event and
 * build the world at every cycle, without planning. Returns the cycles
 * with a plannable world. */
static uint64_t player_only(const char *path, double rate, double *secs, uint64_t *accepted)
{
    cormp_adapter_config_t cfg;
    cormp_adapter_config_default(&cfg);
    if (cormp_adapter_init(&g_ad, &cfg) != CORMP_OK || cormp_eventlog_open(&g_rd, path) != CORMP_OK) {
        return 0;
    }
    double t_start = now_s();
    int64_t period = (int64_t)llround(1e6 / rate);
    cormp_event_t ev;
    uint64_t cycles = 0;
    int have = cormp_eventlog_next(&g_rd, &ev);
    int64_t t = have > 0 ? ev.utime : 0;
    while (have > 0) {
        while (have > 0 && ev.utime <= t) {
            int ch = cormp_adapter_channel_of(&g_ad, ev.channel);
            if (ch >= 0 && ev.data != NULL) {
                if (cormp_adapter_handle(&g_ad, ch, ev.data, ev.data_len, t) == CORMP_OK) {
                    (*accepted)++;
                }
            }
            have = cormp_eventlog_next(&g_rd, &ev);
        }
        uint8_t stale = 0;
        int64_t age[CORMP_N_CHANNELS];
        if (cormp_adapter_build_world(&g_ad, t, &g_world, &stale, age) == CORMP_OK) {
            cycles++;
        }
        t += period;
    }
    *secs = now_s() - t_start;
    cormp_eventlog_close(&g_rd);
    return cycles;
}

int main(int argc, char **argv)
{
    static const struct option longopts[] = {{"minutes", required_argument, NULL, 'm'},
                                             {"objects", required_argument, NULL, 'n'},
                                             {"rate", required_argument, NULL, 'r'},
                                             {"dir", required_argument, NULL, 'd'},
                                             {"repeat", required_argument, NULL, 'k'},
                                             {"keep", no_argument, NULL, 'K'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    double minutes = 45.0, rate = 10.0;
    int objects = 32, repeat = 3, keep = 0, c, ok = 1;
    const char *dir = getenv("TMPDIR");
    if (dir == NULL || dir[0] == '\0') {
        dir = "/tmp";
    }
    while ((c = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
        switch (c) {
        case 'm': ok = ok && parse_num(optarg, &minutes); break;
        case 'n': ok = ok && parse_count(optarg, &objects); break;
        case 'r': ok = ok && parse_num(optarg, &rate); break;
        case 'd': dir = optarg; break;
        case 'k': ok = ok && parse_count(optarg, &repeat); break;
        case 'K': keep = 1; break;
        case 'h': usage(stdout); return 0;
        default: usage(stderr); return 2;
        }
    }
    if (!ok || !(minutes > 0.0 && minutes <= 24 * 60.0) || objects < 0 || objects > 64 || !(rate >= 1.0 && rate <= 50.0) ||
        repeat < 1 || repeat > 100) {
        fprintf(stderr, "cormp-replay-bench: bad arguments\n");
        usage(stderr);
        return 2;
    }
    char log_path[4096], out_dir[4096];
    /* a cut path would write (and remove) somewhere else */
    if (snprintf(log_path, sizeof log_path, "%s/cormp-bench-drive.lcmlog", dir) >= (int)sizeof log_path ||
        snprintf(out_dir, sizeof out_dir, "%s/cormp-bench-out", dir) >= (int)sizeof out_dir) {
        fprintf(stderr, "cormp-replay-bench: --dir is too long\n");
        return 2;
    }

    cormp_synth_t s;
    cormp_synth_default(&s);
    s.duration_s = minutes * 60.0;
    s.rate_hz = rate;
    s.n_objects = objects;
    s.lc_every_s = 60.0;
    uint64_t n_events = 0;
    double tg = now_s();
    if (cormp_synth_write(&s, log_path, &n_events) != CORMP_OK) {
        fprintf(stderr, "cormp-replay-bench: cannot write %s\n", log_path);
        return 1;
    }
    tg = now_s() - tg;
    struct stat sb;
    double mb = stat(log_path, &sb) == 0 ? (double)sb.st_size / 1e6 : 0.0;
    printf("drive: %.0f min at %.6g Hz, %d objects, %llu events, %.1f MB (generated in %.2f s)\n", minutes, rate,
           objects, (unsigned long long)n_events, mb, tg);

    cormp_replay_opts_t o;
    cormp_replay_opts_default(&o);
    o.log_path = log_path;
    o.rate_hz = rate;
    for (int mode = 0; mode < 2; mode++) {
        o.out_dir = mode == 0 ? NULL : out_dir;
        double best = 1e30;
        for (int k = 0; k < repeat; k++) {
            double secs = 0.0;
            if (run_one(&o, &secs) < 0) {
                return 1;
            }
            if (secs < best) {
                best = secs;
            }
        }
        double cycles = (double)g_replay.res.cycles;
        double dur = (double)(g_replay.res.last_us - g_replay.res.first_us) * 1e-6;
        printf("replay, outputs %-3s: %llu cycles in %.3f s = %.0f cycles/s, %.0f x real time, %.2f us/cycle "
               "(best of %d)\n",
               mode == 0 ? "off" : "on", (unsigned long long)g_replay.res.cycles, best, cycles / best, dur / best,
               best / cycles * 1e6, repeat);
        if (mode == 0) {
            printf("  events read %llu = used %llu + rejected %llu + other %llu; driver lane changes %llu left, "
                   "%llu right; fallback cycles %llu\n",
                   (unsigned long long)g_replay.res.ev.read, (unsigned long long)g_replay.res.ev.used,
                   (unsigned long long)g_replay.res.ev.rejected, (unsigned long long)g_replay.res.ev.other_channels,
                   (unsigned long long)g_replay.res.driver_changes[0],
                   (unsigned long long)g_replay.res.driver_changes[1],
                   (unsigned long long)g_replay.res.fallback_cycles);
        }
    }
    double best = 1e30;
    uint64_t pc = 0, accepted = 0;
    for (int k = 0; k < repeat; k++) {
        double secs = 0.0;
        accepted = 0;
        pc = player_only(log_path, rate, &secs, &accepted);
        if (secs < best) {
            best = secs;
        }
    }
    if (pc > 0) {
        printf("player only (read + decode + validate + world, no planning): %llu cycles, %llu events accepted, "
               "%.0f cycles/s, %.2f us/cycle\n",
               (unsigned long long)pc, (unsigned long long)accepted, (double)pc / best, best / (double)pc * 1e6);
    }
    if (!keep) {
        const char *names[5] = {"out.lcmlog", "cycles.jsonl", "cycles.csv", "summary.json", "summary.txt"};
        char p[4200];
        for (int i = 0; i < 5; i++) {
            (void)snprintf(p, sizeof p, "%s/%s", out_dir, names[i]); /* out_dir < 4096, p 4200: fits */
            (void)remove(p);
        }
        (void)remove(out_dir);
        (void)remove(log_path);
    }
    return 0;
}
