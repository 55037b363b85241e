/*
 * Fault injection on the real cormpd binary over LCM udpm (ttl=0, a port of
 * its own per test, run inside a private network namespace by tools/test.sh).
 *
 * Every test checks, besides its own assertions, every MANEUVER that arrives
 * (gd.c): a decision (fallback 0) only when ego, objects and road are all
 * fresh, and any stale or missing one named in stale_mask. Each test ends by
 * stopping the daemon with SIGTERM: it must exit 0 within 2 s (no hang, no
 * crash). Counters are read from STATUS (decoded with the generated types).
 *
 *   test_faults CORMPD [BASE_PORT]
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "adapter.h"
#include "gd.h"
#include "msgs.h"

static const char *g_cormpd;
static int g_port;
static gd_t g;
static uint8_t g_msg[65536];

/* Reason indices as in adapter.h (cormp_rx_reason_t). */
enum { R_DECODE = 0, R_FINGERPRINT, R_SIZE, R_COUNT, R_NOT_FINITE, R_ENUM, R_RANGE, R_UTIME, R_SEQ, R_DUP, R_NO_EGO,
       R_FUTURE };

static int teardown(void **state)
{
    (void)state;
    gd_close(&g);
    return 0;
}

static void start(int index, double rate_hz)
{
    int ok = gd_start(&g, g_cormpd, g_port + index, rate_hz, NULL);
    if (ok != 0) {
        fail_msg("cormpd did not start (see stderr)");
    }
}

/* Stop: exit 0 within 2 s, and no MANEUVER broke the stale rule. */
static void finish(void)
{
    int rc = gd_stop(&g, 2000);
    if (g.violations != 0) {
        fail_msg("%d MANEUVERs planned on stale data without saying so; first: %s", g.violations, g.violation);
    }
    assert_int_equal(g.man_decode_errors, 0);
    assert_int_equal(g.status_decode_errors, 0);
    assert_int_equal(rc, 0);
}

static int64_t rejected_total(const cormp_status_msg_t *s)
{
    int64_t t = 0;
    int ch;
    for (ch = 0; ch < 6; ch++) {
        t += s->rejected[ch];
    }
    return t;
}

static void fresh_status(void)
{
    if (gd_fresh_status(&g, 3000) != 0) {
        fail_msg("no STATUS within 3 s");
    }
}

/* Valid input only: decisions, nothing rejected, every message received. */
static void test_valid_stream_plans(void **state)
{
    int ch;
    (void)state;
    start(0, 20);
    gd_stream(&g, 300, 20, 0);
    g.n_man_fallback = 0; /* before the first input: MISSING fallbacks */
    gd_stream(&g, 1200, 20, 0);
    assert_int_equal(g.man.fallback, 0);
    assert_int_equal(g.man.stale_mask & 7, 0);
    assert_int_equal(g.n_man_fallback, 0);
    fresh_status(); /* (inputs go stale while it waits: no more MANEUVER checks) */
    for (ch = 0; ch < 3; ch++) {
        assert_int_equal(g.status.received[ch], g.sent[ch]);
        assert_int_equal(g.status.rejected[ch], 0);
    }
    assert_true(g.status.cycles >= 20);
    finish();
}

/* Objects stop arriving: within the stale limit the decision becomes the
 * STALE fallback with the objects bit set; decisions return with the data. */
static void test_stale_objects_fall_back(void **state)
{
    int n0;
    (void)state;
    start(1, 20);
    gd_stream(&g, 800, 20, 0);
    assert_int_equal(g.man.fallback, 0);
    gd_stream(&g, 1000, 20, 1u << 1); /* no objects for 1 s */
    assert_int_equal(g.man.fallback, 3); /* CORMP_FB_STALE_INPUT */
    assert_int_equal(g.man.stale_mask & 7, 1 << 1);
    assert_int_equal(g.man.maneuver, 5);  /* STOP */
    assert_true(g.man.input_age_us[1] > GD_STALE_US);
    n0 = g.n_man_fallback;
    assert_true(n0 >= 10); /* ~0.7 s of 20 Hz cycles at least */
    gd_stream(&g, 600, 20, 0);
    assert_int_equal(g.man.fallback, 0);
    /* and nothing at all for 1 s: everything stale, all three bits */
    gd_pump(&g, 1000);
    assert_int_equal(g.man.fallback, 3);
    assert_int_equal(g.man.stale_mask & 7, 7);
    finish();
}

/* Garbage of every kind interleaved with valid messages: each one counted
 * once under its reason in STATUS; an invalid newest message is a fallback. */
static void test_garbage_counted_by_reason(void **state)
{
    static cormp_ego_msg_t ego;
    static cormp_objects_msg_t obj;
    static cormp_road_msg_t road;
    int64_t expect[6][16];
    int i, ch, r, n;
    (void)state;
    memset(expect, 0, sizeof expect);
    start(2, 20);
    for (i = 0; i < 30; i++) {
        int64_t now;
        gd_stream(&g, 50, 20, 0);
        now = gd_wall_us();
        switch (i % 10) {
        case 0: /* random bytes: wrong fingerprint */
            for (n = 0; n < 64; n++) {
                g_msg[n] = (uint8_t)(n * 37 + i);
            }
            gd_send_raw(&g, 0, g_msg, 64);
            expect[0][R_FINGERPRINT]++;
            break;
        case 1: /* too short to hold a fingerprint */
            gd_send_raw(&g, 2, "abc", 3);
            expect[2][R_DECODE]++;
            break;
        case 2: /* a valid ego cut off */
            n = cormp_msgs_encode_channel(0, now, g.seq[0] + 1, g_msg, (int)sizeof g_msg);
            gd_send_raw(&g, 0, g_msg, n - 10);
            expect[0][R_DECODE]++;
            break;
        case 3: /* an ego message on the objects channel */
            n = cormp_msgs_encode_channel(0, now, g.seq[1] + 1, g_msg, (int)sizeof g_msg);
            gd_send_raw(&g, 1, g_msg, n);
            expect[1][R_FINGERPRINT]++;
            break;
        case 4: /* count over capacity */
            cormp_msgs_objects(&obj, now, g.seq[1] + 1, 4);
            obj.n_obj = 65;
            n = cormp_objects_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &obj);
            gd_send_raw(&g, 1, g_msg, n);
            expect[1][R_COUNT]++;
            break;
        case 5: /* NaN speed */
            cormp_msgs_ego(&ego, now, g.seq[0] + 1);
            ego.speed_mps = (double)NAN;
            n = cormp_ego_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &ego);
            gd_send_raw(&g, 0, g_msg, n);
            expect[0][R_NOT_FINITE]++;
            break;
        case 6: /* object class out of range */
            cormp_msgs_objects(&obj, now, g.seq[1] + 1, 4);
            obj.obj[2].cls = 42;
            n = cormp_objects_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &obj);
            gd_send_raw(&g, 1, g_msg, n);
            expect[1][R_ENUM]++;
            break;
        case 7: /* road without an ego lane */
            cormp_msgs_road(&road, now, g.seq[2] + 1);
            road.lane[1].rel_index = 3;
            n = cormp_road_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &road);
            gd_send_raw(&g, 2, g_msg, n);
            expect[2][R_NO_EGO]++;
            break;
        case 8: /* two objects with one id */
            cormp_msgs_objects(&obj, now, g.seq[1] + 1, 4);
            obj.obj[3].id = obj.obj[0].id;
            n = cormp_objects_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &obj);
            gd_send_raw(&g, 1, g_msg, n);
            expect[1][R_DUP]++;
            break;
        default: /* a byte after the message; and a negative width */
            n = cormp_msgs_encode_channel(2, now, g.seq[2] + 1, g_msg, (int)sizeof g_msg);
            g_msg[n] = 0;
            gd_send_raw(&g, 2, g_msg, n + 1);
            expect[2][R_SIZE]++;
            cormp_msgs_ego(&ego, now, g.seq[0] + 1);
            ego.width_m = -2.0;
            n = cormp_ego_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &ego);
            gd_send_raw(&g, 0, g_msg, n);
            expect[0][R_RANGE]++;
            break;
        }
    }
    gd_stream(&g, 300, 20, 0);
    assert_int_equal(g.man.fallback, 0); /* valid again */
    fresh_status();
    for (ch = 0; ch < 6; ch++) {
        int64_t sum = 0;
        assert_int_equal(g.status.received[ch], g.sent[ch]);
        for (r = 0; r < CORMP_N_RX_REASONS; r++) {
            if (g.status.rejected_by_reason[ch][r] != expect[ch][r]) {
                fail_msg("channel %s reason %s: STATUS counts %lld, sent %lld", gd_channel[ch],
                         cormp_rx_reason_str(r), (long long)g.status.rejected_by_reason[ch][r],
                         (long long)expect[ch][r]);
            }
            sum += expect[ch][r];
        }
        assert_int_equal(g.status.rejected[ch], sum);
    }
    /* A bad newest ego message: the fallback says INVALID (not a decision on
     * the previous ego, not silence). */
    gd_stream(&g, 300, 20, 0);
    assert_int_equal(g.man.fallback, 0);
    cormp_msgs_ego(&ego, gd_wall_us(), g.seq[0] + 1);
    ego.speed_mps = (double)INFINITY;
    n = cormp_ego_msg_t_encode(g_msg, 0, (int)sizeof g_msg, &ego);
    gd_send_raw(&g, 0, g_msg, n);
    for (i = 0; i < 3; i++) { /* 150 ms: the other inputs stay fresh */
        gd_send_valid(&g, 1, 0);
        gd_send_valid(&g, 2, 0);
        gd_pump(&g, 50);
    }
    assert_int_equal(g.man.fallback, 1); /* CORMP_FB_INVALID_INPUT */
    assert_int_equal(g.man.status, -2);  /* CORMP_ERR_NOT_FINITE */
    finish();
}

/* Sequence numbers repeated and going backwards (utime still increasing),
 * and the very same message twice: counted under SEQ and UTIME. */
static void test_sequence_and_duplicates(void **state)
{
    static const int seq[] = {1, 2, 3, 3, 4, 2, 5, 6, 6, 6, 7, 1, 8, 9, 10};
    int i, n, bad_seq = 0, dup = 0;
    int64_t top = 0;
    (void)state;
    start(3, 20);
    for (i = 0; i < (int)(sizeof seq / sizeof seq[0]); i++) {
        gd_send_valid(&g, 1, 0);
        gd_send_valid(&g, 2, 0);
        n = cormp_msgs_encode_channel(0, gd_wall_us(), seq[i], g_msg, (int)sizeof g_msg);
        gd_send_raw(&g, 0, g_msg, n);
        if (seq[i] <= top) {
            bad_seq++;
        } else {
            top = seq[i];
            if (i % 4 == 0) { /* the same bytes again: an older utime is never newer data */
                gd_send_raw(&g, 0, g_msg, n);
                dup++;
            }
        }
        gd_pump(&g, 50);
    }
    fresh_status();
    assert_int_equal(g.status.rejected_by_reason[0][R_SEQ], bad_seq);
    assert_int_equal(g.status.rejected_by_reason[0][R_UTIME], dup);
    assert_int_equal(g.status.rejected[0], bad_seq + dup);
    assert_int_equal(g.status.received[0], (int64_t)(sizeof seq / sizeof seq[0]) + dup);
    finish();
}

/* utime jumps: one message 5 s ahead (FUTURE), one 2 s behind (UTIME); then
 * a publisher whose clock runs 2 s behind: its data is stale, so every cycle
 * is the STALE fallback with the ego bit, never a decision on it. */
static void test_utime_jumps(void **state)
{
    int i;
    int64_t fut, back;
    (void)state;
    start(4, 20);
    gd_stream(&g, 500, 20, 0);
    gd_send_valid(&g, 0, gd_wall_us() + 5000000);
    gd_stream(&g, 300, 20, 0);
    gd_send_valid(&g, 0, gd_wall_us() - 2000000);
    gd_stream(&g, 300, 20, 0);
    assert_int_equal(g.man.fallback, 0);
    for (i = 0; i < 20; i++) { /* 1 s of ego 2 s behind */
        gd_send_valid(&g, 0, gd_wall_us() - 2000000);
        gd_send_valid(&g, 1, 0);
        gd_send_valid(&g, 2, 0);
        gd_pump(&g, 50);
    }
    assert_int_equal(g.man.fallback, 3);
    assert_int_equal(g.man.stale_mask & 7, 1);
    fresh_status();
    fut = g.status.rejected_by_reason[0][R_FUTURE];
    back = g.status.rejected_by_reason[0][R_UTIME];
    assert_int_equal(fut, 1);
    assert_int_equal(back, 1 + 20); /* the lagging messages are all older than the last accepted */
    finish();
}

/* A burst of 3000 objects messages in a few ms, with ego and road at 20 Hz:
 * the daemon keeps cycling, nothing valid is rejected, decisions resume. */
static void test_burst(void **state)
{
    int i;
    int64_t cycles0;
    (void)state;
    start(5, 20);
    gd_stream(&g, 300, 20, 0);
    fresh_status();
    cycles0 = g.status.cycles;
    for (i = 0; i < 3000; i++) {
        gd_send_valid(&g, 1, gd_wall_us());
    }
    gd_stream(&g, 1500, 20, 0);
    assert_int_equal(g.man.fallback, 0);
    fresh_status();
    assert_true(g.status.cycles > cycles0 + 20);
    assert_int_equal(rejected_total(&g.status), 0);
    assert_true(g.status.received[1] > 1000); /* LCM may drop some of a burst; most arrive */
    finish();
}

/* SIGTERM while the daemon is busy (draining a burst), several times: it
 * exits 0 within 2 s each time. */
static void test_sigterm_during_cycle(void **state)
{
    static const int delay_us[] = {0, 2000, 10000, 40000};
    int k, i;
    (void)state;
    for (k = 0; k < 4; k++) {
        struct timespec ts = {0, delay_us[k] * 1000L};
        int rc;
        start(6 + k, 50);
        gd_stream(&g, 200, 50, 0);
        for (i = 0; i < 1500; i++) {
            gd_send_valid(&g, 1, gd_wall_us());
        }
        nanosleep(&ts, NULL);
        rc = gd_stop(&g, 2000);
        if (rc != 0) {
            fail_msg("SIGTERM %d us into a burst: exit status %d (-1: hung or crashed)", delay_us[k], rc);
        }
        gd_close(&g);
    }
}

/* Configurations cormpd must refuse: exit status 2 within 2 s and a message
 * naming the file; never start planning on defaults. */
static int run_config(const char *path, int as_nobody, char *err, size_t errlen)
{
    int pipefd[2], st = 0;
    pid_t pid;
    ssize_t n;
    int64_t waited = 0;
    if (pipe(pipefd) != 0) {
        return -1;
    }
    pid = fork();
    if (pid == 0) {
        char *argv[] = {(char *)g_cormpd, (char *)"--check-config", (char *)path, NULL};
        int devnull = open("/dev/null", O_WRONLY);
        dup2(pipefd[1], 2);
        if (devnull >= 0) {
            dup2(devnull, 1);
        }
        close(pipefd[0]);
        if (as_nobody && (setgid(65534) != 0 || setuid(65534) != 0)) {
            _exit(99);
        }
        execv(g_cormpd, argv);
        _exit(98);
    }
    close(pipefd[1]);
    for (;;) {
        struct timespec ts = {0, 10000000L};
        if (waitpid(pid, &st, WNOHANG) == pid) {
            break;
        }
        if ((waited += 10) > 2000) {
            kill(pid, SIGKILL);
            waitpid(pid, &st, 0);
            close(pipefd[0]);
            return -1;
        }
        nanosleep(&ts, NULL);
    }
    n = read(pipefd[0], err, errlen - 1);
    err[n > 0 ? n : 0] = '\0';
    close(pipefd[0]);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_bad_config_refused(void **state)
{
    char dir[128], path[192], err[1024];
    FILE *f;
    int rc;
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/cormp-gates-cfg-XXXXXX");
    assert_non_null(mkdtemp(dir));

    snprintf(path, sizeof path, "%s/missing.ini", dir);
    rc = run_config(path, 0, err, sizeof err);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, "missing.ini"));

    snprintf(path, sizeof path, "%s/binary.ini", dir);
    f = fopen(path, "wb");
    assert_non_null(f);
    fwrite("\x7f" "ELF\x02\x01\x01\0\0\0[\xff\xfe]\n=\n\x01\x02", 1, 20, f);
    fclose(f);
    rc = run_config(path, 0, err, sizeof err);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, "binary.ini"));

    snprintf(path, sizeof path, "%s/range.ini", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("[daemon]\nrate_hz = 0\n", f);
    fclose(f);
    rc = run_config(path, 0, err, sizeof err);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, "range.ini"));

    /* unreadable: mode 000 (root reads anything, so run as nobody then) */
    snprintf(path, sizeof path, "%s/unreadable.ini", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("[daemon]\nrate_hz = 10\n", f);
    fclose(f);
    assert_int_equal(chmod(path, 0), 0);
    assert_int_equal(chmod(dir, 0755), 0);
    rc = run_config(path, geteuid() == 0, err, sizeof err);
    if (rc == 99) {
        skip(); /* cannot drop privileges here */
    }
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, "unreadable.ini"));
    unlink(path);
    snprintf(path, sizeof path, "%s/missing.ini", dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/binary.ini", dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/range.ini", dir);
    unlink(path);
    rmdir(dir);
}

/* A folder given as the configuration file is not a configuration. */
static void test_directory_as_config_refused(void **state)
{
    char err[1024];
    (void)state;
    assert_int_equal(run_config("/", 0, err, sizeof err), 2);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_valid_stream_plans, teardown),
        cmocka_unit_test_teardown(test_stale_objects_fall_back, teardown),
        cmocka_unit_test_teardown(test_garbage_counted_by_reason, teardown),
        cmocka_unit_test_teardown(test_sequence_and_duplicates, teardown),
        cmocka_unit_test_teardown(test_utime_jumps, teardown),
        cmocka_unit_test_teardown(test_burst, teardown),
        cmocka_unit_test_teardown(test_sigterm_during_cycle, teardown),
        cmocka_unit_test(test_bad_config_refused),
        cmocka_unit_test(test_directory_as_config_refused),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s CORMPD [BASE_PORT]\n", argv[0]);
        return 2;
    }
    g_cormpd = argv[1];
    g_port = argc > 2 ? atoi(argv[2]) : 7840;
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
