/*
 * Soak: cormpd at 50 Hz with valid input at 50 Hz (ego, objects, road; signals
 * and route at 10 Hz) for MINUTES, sampling the daemon's RSS (/proc/PID/status)
 * and its STATUS counters. Fails when:
 *  - RSS grows: the largest sample after the warm-up (the first 10 % of the run,
 *    at least 5 s) exceeds the first sample after it by more than 256 kB;
 *  - any message is rejected (only valid input is sent);
 *  - a fallback happens after the warm-up (fresh valid input all along);
 *  - overruns exceed 0.5 % of the cycles (plus 5);
 *  - a MANEUVER planned on stale data without saying so, or the daemon does
 *    not exit 0 on SIGTERM within 2 s.
 * Prints one line per sample and a summary.
 *
 *   cormp-gates-soak CORMPD MINUTES [PORT [RATE_HZ]]
 * (RATE_HZ, default 50, is both the input rate and the daemon's rate; the
 * valgrind gate runs it slower.)
 */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "gd.h"

static gd_t g;

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static int64_t total(const int64_t v[6])
{
    int64_t t = 0;
    int i;
    for (i = 0; i < 6; i++) {
        t += v[i];
    }
    return t;
}

int main(int argc, char **argv)
{
    double minutes, rate;
    int port, fail = 0, rc, tick = 0;
    int64_t t0, end, warm_end, next_sample;
    long rss_base = -1, rss_max = 0, rss_first = -1;
    int64_t fallbacks_warm = -1, cycles_warm = 0;

    if (argc < 3) {
        fprintf(stderr, "usage: %s CORMPD MINUTES [PORT]\n", argv[0]);
        return 2;
    }
    minutes = atof(argv[2]);
    port = argc > 3 ? atoi(argv[3]) : 7870;
    rate = argc > 4 ? atof(argv[4]) : 50.0;
    if (!(rate >= 1.0 && rate <= 50.0)) {
        fprintf(stderr, "soak: RATE_HZ must be in [1, 50]\n");
        return 2;
    }
    signal(SIGPIPE, SIG_IGN);
    if (gd_start(&g, argv[1], port, rate, "[inputs]\nstale_signals_ms = 500\n") != 0) {
        gd_close(&g);
        return 1;
    }
    t0 = mono_us();
    end = t0 + (int64_t)(minutes * 60e6);
    warm_end = t0 + ((int64_t)(minutes * 6e6) > 5000000 ? (int64_t)(minutes * 6e6) : 5000000);
    next_sample = t0 + 5000000;
    printf("soak: %.2f min, input %g Hz, cormpd %g Hz, pid %ld\n", minutes, rate, rate, (long)g.pid);
    printf("%8s %8s %10s %9s %9s %9s %10s\n", "t_s", "rss_kB", "cycles", "fallbacks", "overruns", "rejected",
           "received");
    while (mono_us() < end) {
        int64_t next = mono_us() + (int64_t)(1e6 / rate);
        int ch;
        for (ch = 0; ch < 3; ch++) {
            gd_send_valid(&g, ch, 0);
        }
        if (tick % 5 == 0) {
            gd_send_valid(&g, 3, 0);
            gd_send_valid(&g, 4, 0);
        }
        tick++;
        while (mono_us() < next) {
            int64_t left = next - mono_us();
            (void)lcm_handle_timeout(g.lcm, (int)(left / 1000) + 1);
        }
        if (mono_us() >= next_sample) {
            long rss = gd_rss_kb(g.pid);
            next_sample += 5000000;
            if (rss < 0) {
                printf("soak: cormpd is gone\n");
                fail = 1;
                break;
            }
            if (rss_first < 0) {
                rss_first = rss;
            }
            if (mono_us() >= warm_end) {
                if (rss_base < 0) {
                    rss_base = rss;
                    fallbacks_warm = g.status.fallbacks;
                    cycles_warm = g.status.cycles;
                }
                if (rss > rss_max) {
                    rss_max = rss;
                }
            }
            printf("%8.0f %8ld %10lld %9lld %9lld %9lld %10lld\n", (double)(mono_us() - t0) / 1e6, rss,
                   (long long)g.status.cycles, (long long)g.status.fallbacks, (long long)g.status.overruns,
                   (long long)total(g.status.rejected), (long long)total(g.status.received));
            fflush(stdout);
        }
    }
    {
        /* the last counters: keep the input going until two more STATUS arrive
         * (waiting in silence would make the inputs stale) */
        int n0 = g.n_status;
        int64_t stop_at = mono_us() + 3000000;
        while (g.n_status < n0 + 2 && mono_us() < stop_at) {
            int ch;
            for (ch = 0; ch < 3; ch++) {
                gd_send_valid(&g, ch, 0);
            }
            gd_pump(&g, (int)(1000.0 / rate));
        }
        if (g.n_status < n0 + 2) {
            printf("soak: no STATUS at the end\n");
            fail = 1;
        }
    }
    if (getenv("CORMP_GATES_SANITIZED") != NULL) {
        printf("soak: RSS check skipped (sanitizer build: ASan's quarantine grows by design)\n");
    } else if (rss_base >= 0 && rss_max - rss_base > 256) {
        printf("soak: FAIL RSS grew from %ld kB to %ld kB after the warm-up\n", rss_base, rss_max);
        fail = 1;
    }
    if (total(g.status.rejected) != 0) {
        printf("soak: FAIL %lld messages rejected, only valid input was sent\n",
               (long long)total(g.status.rejected));
        fail = 1;
    }
    if (fallbacks_warm >= 0 && g.status.fallbacks > fallbacks_warm) {
        printf("soak: FAIL %lld fallbacks after the warm-up on fresh valid input (MANEUVERs seen: %d invalid "
               "input, %d none feasible, %d stale; last status %d, ages %lld %lld %lld us)\n",
               (long long)(g.status.fallbacks - fallbacks_warm), g.n_fb[1], g.n_fb[2], g.n_fb[3], g.man.status,
               (long long)g.man.input_age_us[0], (long long)g.man.input_age_us[1], (long long)g.man.input_age_us[2]);
        fail = 1;
    }
    if (g.status.overruns > 5 + g.status.cycles / 200) {
        printf("soak: FAIL %lld overruns in %lld cycles\n", (long long)g.status.overruns,
               (long long)g.status.cycles);
        fail = 1;
    }
    if (g.violations != 0) {
        printf("soak: FAIL %d MANEUVERs on stale data without saying so: %s\n", g.violations, g.violation);
        fail = 1;
    }
    rc = gd_stop(&g, 2000);
    if (rc != 0) {
        printf("soak: FAIL cormpd exit status %d after SIGTERM\n", rc);
        fail = 1;
    }
    printf("soak: %s: %lld cycles (%lld after warm-up), %lld MANEUVERs seen, RSS %ld kB at start, %ld kB after "
           "warm-up, %ld kB max; %lld fallbacks, %lld overruns, %lld rejected, cycle max %d us\n",
           fail ? "FAIL" : "ok", (long long)g.status.cycles, (long long)(g.status.cycles - cycles_warm), 
           (long long)g.n_man, rss_first, rss_base, rss_max, (long long)g.status.fallbacks,
           (long long)g.status.overruns, (long long)total(g.status.rejected), g.status.cycle_us_max);
    gd_close(&g);
    return fail;
}
