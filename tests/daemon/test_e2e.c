/*
 * End to end: the real cormpd binary over udpm on loopback. A scripted
 * perception sequence from this test publisher; MANEUVER arrives at the
 * configured rate with the expected decisions; objects stop and the
 * fallback with its reason follows within two cycles; a burst of 1000
 * messages is survived and every one is accounted for in STATUS; SIGTERM
 * ends cormpd with exit status 0.
 *
 *   test_daemon_e2e CORMPD_BINARY LCM_URL
 *
 * Needs a multicast route (tools/test.sh runs the suite in a private
 * network namespace with `ip route add 224.0.0.0/4 dev lo`).
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "adapter.h"
#include "testmsg.h"

#define RATE_HZ 10
#define PERIOD_US (1000000 / RATE_HZ)
#define STALE_OBJECTS_MS 100
#define PUB_PERIOD_US 50000 /* the perception publisher runs at 20 Hz */
#define BURST 1000

static const char *g_cormpd;
static const char *g_url;
static char g_ini[64];
static char g_log[96];
static pid_t g_pid = -1;
static lcm_t *g_lcm;
static uint8_t buf[TESTMSG_MAX_BYTES];
static cormp_ego_msg_t ego;
static cormp_objects_msg_t objs;
static cormp_road_msg_t road;

/* what this test published, per input channel */
static long g_sent[CORMP_N_CHANNELS];
static int64_t g_seq[CORMP_N_CHANNELS];

#define MAX_MAN 512
static cormp_maneuver_msg_t g_man[MAX_MAN];
static int g_n_man;
static cormp_status_msg_t g_status;
static int g_n_status;

typedef enum { SCENE_FREE, SCENE_STATIC_AHEAD, SCENE_NO_OBJECTS } scene_t;

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static const char *channel(int ch)
{
    static const char *const names[CORMP_N_CHANNELS] = {"CORMP_EGO", "CORMP_OBJECTS", "CORMP_ROAD",
                                                        "CORMP_SIGNALS", "CORMP_ROUTE", "CORMP_COMMAND"};
    return names[ch];
}

static void on_maneuver(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (g_n_man < MAX_MAN && cormp_adapter_decode_maneuver(rb->data, (int)rb->data_size, &g_man[g_n_man]) == 0) {
        g_n_man++;
    }
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (cormp_adapter_decode_status(rb->data, (int)rb->data_size, &g_status) == 0) {
        g_n_status++;
    }
}

static void pub(int ch, int len)
{
    assert_int_equal(lcm_publish(g_lcm, channel(ch), buf, (unsigned)len), 0);
    g_sent[ch]++;
}

static void publish_scene(scene_t scene)
{
    int64_t t = wall_us();
    testmsg_ego(&ego, t, ++g_seq[CORMP_CH_EGO]);
    pub(CORMP_CH_EGO, testmsg_encode_ego(&ego, buf));
    testmsg_road(&road, t, ++g_seq[CORMP_CH_ROAD]);
    pub(CORMP_CH_ROAD, testmsg_encode_road(&road, buf));
    if (scene == SCENE_NO_OBJECTS) {
        return;
    }
    testmsg_objects(&objs, t, ++g_seq[CORMP_CH_OBJECTS], scene == SCENE_FREE ? 0 : 1);
    if (scene == SCENE_STATIC_AHEAD) {
        /* a broken-down car 50 m ahead in the ego lane; the left lane is free */
        objs.obj[0].cls = CORMP_CLASS_STATIC;
        objs.obj[0].x_m = 50.0;
        objs.obj[0].vx_mps = 0.0;
    }
    pub(CORMP_CH_OBJECTS, testmsg_encode_objects(&objs, buf));
}

/* Publish the scene at 20 Hz (scene < 0: nothing) and receive for ms. */
static void pump(int scene, int ms)
{
    int64_t end = wall_us() + (int64_t)ms * 1000, next = wall_us();
    struct pollfd pfd;
    pfd.fd = lcm_get_fileno(g_lcm);
    pfd.events = POLLIN;
    for (;;) {
        int64_t now = wall_us(), wait_us;
        if (now >= end) {
            break;
        }
        if (scene >= 0 && now >= next) {
            publish_scene((scene_t)scene);
            next += PUB_PERIOD_US;
        }
        wait_us = (scene >= 0 ? next : end) - now;
        if (wait_us > end - now) {
            wait_us = end - now;
        }
        if (poll(&pfd, 1, (int)(wait_us / 1000) + 1) > 0) {
            assert_int_equal(lcm_handle(g_lcm), 0);
        }
    }
}

static int wait_exit(pid_t pid, int timeout_ms, int *status)
{
    int i;
    for (i = 0; i < timeout_ms / 10; i++) {
        pid_t r = waitpid(pid, status, WNOHANG);
        if (r == pid) {
            return 1;
        }
        struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    return 0;
}

/* Run cormpd with args, stderr into g_log; returns the exit status, or -1
 * if it did not exit within timeout_ms (then it is killed). */
static int run_cormpd(char *const args[], int timeout_ms)
{
    int status = 0;
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int fd = open(g_log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 2);
            dup2(fd, 1);
        }
        execv(g_cormpd, args);
        _exit(127);
    }
    if (!wait_exit(pid, timeout_ms, &status)) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        return -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

static int log_contains(const char *what)
{
    static char text[8192];
    size_t n;
    FILE *f = fopen(g_log, "r");
    if (f == NULL) {
        return 0;
    }
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    return strstr(text, what) != NULL;
}

static void test_bad_config_and_bad_url_exit_nonzero(void **state)
{
    char bad_ini[64];
    FILE *f;
    int fd;
    (void)state;
    snprintf(bad_ini, sizeof bad_ini, "/tmp/cormpd-bad-XXXXXX");
    fd = mkstemp(bad_ini);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    fputs("[daemon]\nrate_hz = 10\n[planner]\nttc_min = 2\n", f);
    fclose(f);
    {
        char *args[] = {(char *)"cormpd", (char *)"--check-config", bad_ini, NULL};
        assert_int_equal(run_cormpd(args, 5000), 2);
        assert_true(log_contains(":4: unknown key 'ttc_min' in [planner]"));
    }
    unlink(bad_ini);
    {
        /* a folder given for the file: refused, not planning on defaults */
        char *args[] = {(char *)"cormpd", (char *)"--check-config", (char *)"/tmp", NULL};
        assert_int_equal(run_cormpd(args, 5000), 2);
        assert_true(log_contains("/tmp: is a directory, not a config file"));
    }
    {
        /* a FIFO nobody writes to: refused at once, no hang at start-up */
        char dir[64], fifo[80];
        snprintf(dir, sizeof dir, "/tmp/cormpd-e2e-XXXXXX");
        assert_non_null(mkdtemp(dir));
        snprintf(fifo, sizeof fifo, "%s/cormpd.ini", dir);
        assert_int_equal(mkfifo(fifo, 0600), 0);
        {
            char *args[] = {(char *)"cormpd", (char *)"--config", fifo, NULL};
            assert_int_equal(run_cormpd(args, 5000), 2);
            assert_true(log_contains("not a regular file"));
        }
        unlink(fifo);
        rmdir(dir);
    }
    {
        char *args[] = {(char *)"cormpd", (char *)"--rate", (char *)"80", NULL};
        assert_int_equal(run_cormpd(args, 5000), 2);
        assert_true(log_contains("out of range [1, 50]"));
    }
    {
        char *args[] = {(char *)"cormpd", (char *)"--url", (char *)"nosuch://provider", NULL};
        assert_int_equal(run_cormpd(args, 5000), 1);
        assert_true(log_contains("cannot start LCM on 'nosuch://provider'"));
    }
    {
        char *args[] = {(char *)"cormpd", (char *)"--check-config", g_ini, NULL};
        assert_int_equal(run_cormpd(args, 5000), 0);
        assert_true(log_contains("configuration ok"));
        assert_true(log_contains("stale_objects_ms = 100"));
    }
    {
        char *args[] = {(char *)"cormpd", (char *)"--version", NULL};
        assert_int_equal(run_cormpd(args, 5000), 0);
        assert_true(log_contains("cormpd " CORMP_VERSION_STRING));
    }
    {
        char *args[] = {(char *)"cormpd", (char *)"--help", NULL};
        assert_int_equal(run_cormpd(args, 5000), 0);
        assert_true(log_contains("--stale-objects-ms"));
        assert_true(log_contains("ip route add 224.0.0.0/4 dev lo"));
    }
    {
        char *args[] = {(char *)"cormpd", (char *)"--no-such-flag", NULL};
        assert_int_equal(run_cormpd(args, 5000), 2);
    }
}

static void test_start(void **state)
{
    char *args[] = {(char *)"cormpd", (char *)"--config", g_ini, NULL};
    int i;
    (void)state;
    g_pid = fork();
    assert_true(g_pid >= 0);
    if (g_pid == 0) {
        int fd = open(g_log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 2);
        }
        execv(g_cormpd, args);
        _exit(127);
    }
    /* cormpd publishes from its first cycle on, inputs or not */
    for (i = 0; i < 30 && g_n_man == 0; i++) {
        pump(SCENE_FREE, 100);
    }
    assert_true(g_n_man > 0);
}

static void test_rate_and_decisions_on_a_free_road(void **state)
{
    int first, i, planned = 0;
    (void)state;
    pump(SCENE_FREE, 500); /* inputs arrive, planning starts */
    first = g_n_man;
    pump(SCENE_FREE, 2000);
    /* 2 s at 10 Hz: 20 decisions (a margin for scheduling, not a timing test) */
    assert_in_range(g_n_man - first, 17, 23);
    for (i = first; i < g_n_man; i++) {
        const cormp_maneuver_msg_t *m = &g_man[i];
        assert_int_equal(m->seq, g_man[i - 1].seq + 1); /* none lost, none repeated */
        assert_int_equal(m->fallback, CORMP_FB_NONE);
        assert_int_equal(m->eval[m->maneuver].feasible, 1);
        /* ego in the rightmost lane */
        assert_int_equal(m->eval[CORMP_M_CLR].reject, CORMP_REJ_NO_LANE);
        assert_true(m->input_age_us[CORMP_CH_OBJECTS] >= 0 && m->input_age_us[CORMP_CH_OBJECTS] < 100000);
        planned++;
    }
    assert_true(planned >= 17);
}

static void test_static_car_ahead_changes_lane_left(void **state)
{
    int first, i;
    (void)state;
    first = g_n_man;
    pump(SCENE_STATIC_AHEAD, 1000);
    assert_true(g_n_man - first >= 8);
    /* from the second decision on (the first may still see the free road) */
    for (i = first + 1; i < g_n_man; i++) {
        const cormp_maneuver_msg_t *m = &g_man[i];
        assert_int_equal(m->fallback, CORMP_FB_NONE);
        assert_int_equal(m->maneuver, CORMP_M_CLL);
        assert_int_equal(m->target_lane_rel, 1);
        assert_int_equal(m->eval[CORMP_M_KLS].feasible, 0);
        assert_true(m->eval[CORMP_M_KLS].reject == CORMP_REJ_COLLISION ||
                    m->eval[CORMP_M_KLS].reject == CORMP_REJ_TTC);
    }
}

static void test_objects_stop_gives_fallback_within_two_cycles(void **state)
{
    int64_t last_objects;
    int first, i, after_limit = 0, fb_at = -1;
    (void)state;
    pump(SCENE_FREE, 500);
    last_objects = objs.utime;
    first = g_n_man;
    pump(SCENE_NO_OBJECTS, 800);
    for (i = first; i < g_n_man; i++) {
        const cormp_maneuver_msg_t *m = &g_man[i];
        if (m->utime - last_objects <= STALE_OBJECTS_MS * 1000) {
            continue;
        }
        /* past the limit: the fallback, and why */
        after_limit++;
        if (m->fallback != CORMP_FB_NONE && fb_at < 0) {
            fb_at = after_limit;
        }
        if (fb_at > 0) {
            assert_int_equal(m->fallback, CORMP_FB_STALE_INPUT);
            assert_int_equal(m->status, CORMP_ERR_STALE);
            assert_int_equal(m->maneuver, CORMP_M_STOP);
            assert_true(m->stale_mask & (1 << CORMP_CH_OBJECTS));
            assert_false(m->stale_mask & (1 << CORMP_CH_EGO));
            assert_true(m->input_age_us[CORMP_CH_OBJECTS] > STALE_OBJECTS_MS * 1000);
        }
    }
    assert_true(after_limit >= 4);
    assert_in_range(fb_at, 1, 2);
    /* STATUS says degraded and why */
    pump(SCENE_NO_OBJECTS, 1100);
    assert_int_equal(g_status.health, 1);
    assert_int_equal(g_status.last_fallback, CORMP_FB_STALE_INPUT);
    assert_true(g_status.stale_mask & (1 << CORMP_CH_OBJECTS));
    /* objects are back: planning resumes */
    first = g_n_man;
    pump(SCENE_FREE, 500);
    assert_int_equal(g_man[g_n_man - 1].fallback, CORMP_FB_NONE);
}

/* Be quiet, then wait for a STATUS sent after every message was drained. */
static void quiet_status(cormp_status_msg_t *st)
{
    int i, before;
    pump(-1, 300);
    before = g_n_status;
    for (i = 0; i < 25 && g_n_status == before; i++) {
        pump(-1, 100);
    }
    assert_true(g_n_status > before);
    *st = g_status;
}

static void test_burst_of_1000_is_counted(void **state)
{
    static cormp_status_msg_t s0, s1;
    long sent0[CORMP_N_CHANNELS];
    int64_t t;
    int i, ch, r;
    (void)state;
    quiet_status(&s0);
    memcpy(sent0, g_sent, sizeof sent0);
    /* 1000 messages as fast as they go: 400 valid ego, 200 ego repeating a
     * utime (UTIME), 200 truncated objects (DECODE), 200 ego messages on
     * the road channel (FINGERPRINT) */
    t = wall_us();
    for (i = 0; i < BURST / 5; i++) {
        int len;
        testmsg_ego(&ego, t + 2 * i, ++g_seq[CORMP_CH_EGO]);
        len = testmsg_encode_ego(&ego, buf);
        pub(CORMP_CH_EGO, len);
        pub(CORMP_CH_ROAD, len);
        testmsg_ego(&ego, t + 2 * i + 1, ++g_seq[CORMP_CH_EGO]);
        pub(CORMP_CH_EGO, testmsg_encode_ego(&ego, buf));
        testmsg_ego(&ego, t + 2 * i + 1, ++g_seq[CORMP_CH_EGO]);
        pub(CORMP_CH_EGO, testmsg_encode_ego(&ego, buf));
        testmsg_objects(&objs, t + 2 * i, ++g_seq[CORMP_CH_OBJECTS], 3);
        pub(CORMP_CH_OBJECTS, testmsg_encode_objects(&objs, buf) / 2);
    }
    quiet_status(&s1);
    assert_int_equal(kill(g_pid, 0), 0); /* still running */

    /* every message arrived and is either accepted or rejected for a reason */
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        long sum = 0;
        assert_int_equal(s1.received[ch] - s0.received[ch], g_sent[ch] - sent0[ch]);
        for (r = 0; r < CORMP_STATUS_MSG_T_N_REASONS; r++) {
            sum += (long)s1.rejected_by_reason[ch][r];
        }
        assert_int_equal(sum, s1.rejected[ch]);
    }
    assert_int_equal(g_sent[CORMP_CH_EGO] - sent0[CORMP_CH_EGO], 3 * BURST / 5);
    assert_int_equal(s1.rejected_by_reason[CORMP_CH_EGO][CORMP_RX_UTIME] -
                         s0.rejected_by_reason[CORMP_CH_EGO][CORMP_RX_UTIME], BURST / 5);
    assert_int_equal(s1.rejected[CORMP_CH_EGO] - s0.rejected[CORMP_CH_EGO], BURST / 5);
    assert_int_equal(s1.rejected_by_reason[CORMP_CH_OBJECTS][CORMP_RX_DECODE] -
                         s0.rejected_by_reason[CORMP_CH_OBJECTS][CORMP_RX_DECODE], BURST / 5);
    assert_int_equal(s1.rejected[CORMP_CH_OBJECTS] - s0.rejected[CORMP_CH_OBJECTS], BURST / 5);
    assert_int_equal(s1.rejected_by_reason[CORMP_CH_ROAD][CORMP_RX_FINGERPRINT] -
                         s0.rejected_by_reason[CORMP_CH_ROAD][CORMP_RX_FINGERPRINT], BURST / 5);
    assert_int_equal(s1.rejected[CORMP_CH_ROAD] - s0.rejected[CORMP_CH_ROAD], BURST / 5);
    /* and it plans again once proper perception is back */
    pump(SCENE_FREE, 600);
    assert_int_equal(g_man[g_n_man - 1].fallback, CORMP_FB_NONE);
}

static void test_sigterm_exits_cleanly(void **state)
{
    int status = 0;
    (void)state;
    assert_true(g_pid > 0);
    assert_int_equal(kill(g_pid, SIGTERM), 0);
    assert_true(wait_exit(g_pid, 3000, &status));
    g_pid = -1;
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_true(log_contains("cormpd: stopped after"));
}

static int group_setup(void **state)
{
    FILE *f;
    int fd;
    (void)state;
    snprintf(g_ini, sizeof g_ini, "/tmp/cormpd-e2e-XXXXXX");
    fd = mkstemp(g_ini);
    if (fd < 0) {
        return -1;
    }
    f = fdopen(fd, "w");
    fprintf(f,
            "[lcm]\nurl = %s\nqueue_capacity = 5000\n"
            "[inputs]\nstale_objects_ms = %d\n"
            "[daemon]\nrate_hz = %d\n",
            g_url, STALE_OBJECTS_MS, RATE_HZ);
    fclose(f);
    snprintf(g_log, sizeof g_log, "%s.log", g_ini);
    g_lcm = lcm_create(g_url);
    if (g_lcm == NULL) {
        fprintf(stderr, "cannot start LCM on %s: is there a multicast route?\n", g_url);
        return -1;
    }
    if (lcm_subscribe(g_lcm, "CORMP_MANEUVER", on_maneuver, NULL) == NULL ||
        lcm_subscribe(g_lcm, "CORMP_STATUS", on_status, NULL) == NULL) {
        return -1;
    }
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    if (g_pid > 0) {
        kill(g_pid, SIGKILL);
        waitpid(g_pid, NULL, 0);
    }
    if (g_lcm != NULL) {
        lcm_destroy(g_lcm);
    }
    unlink(g_ini);
    if (getenv("CORMP_KEEP_LOG") == NULL) {
        unlink(g_log);
    } else {
        fprintf(stderr, "cormpd log: %s\n", g_log);
    }
    return 0;
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_config_and_bad_url_exit_nonzero),
        cmocka_unit_test(test_start),
        cmocka_unit_test(test_rate_and_decisions_on_a_free_road),
        cmocka_unit_test(test_static_car_ahead_changes_lane_left),
        cmocka_unit_test(test_objects_stop_gives_fallback_within_two_cycles),
        cmocka_unit_test(test_burst_of_1000_is_counted),
        cmocka_unit_test(test_sigterm_exits_cleanly),
    };
    if (argc < 3) {
        fprintf(stderr, "usage: %s CORMPD_BINARY LCM_URL\n", argv[0]);
        return 2;
    }
    g_cormpd = argv[1];
    g_url = argv[2];
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests_name("daemon_e2e_udpm", tests, group_setup, group_teardown);
}
