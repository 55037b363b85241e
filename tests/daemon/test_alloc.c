/*
 * No heap after init: malloc, calloc and realloc are interposed (this
 * executable's definitions win over libc's for every shared library too)
 * and counted, split by who called: inside lcm_handle / lcm_publish (made
 * visible with the linker's --wrap), in another thread (liblcm's receive
 * thread for udpm), or anywhere else in the cycle (the project's code,
 * which must be zero). The liblcm figures are printed for the README.
 *
 * argv[1] (optional): LCM URL, default memq://.
 */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "adapter.h"
#include "daemon.h"
#include "testmsg.h"

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t m);
extern void *__libc_realloc(void *p, size_t n);
int __real_lcm_handle(lcm_t *lcm);
int __wrap_lcm_handle(lcm_t *lcm);
int __real_lcm_publish(lcm_t *lcm, const char *channel, const void *data, unsigned int len);
int __wrap_lcm_publish(lcm_t *lcm, const char *channel, const void *data, unsigned int len);

static pthread_t g_main;
static volatile int g_counting;
static volatile int g_in_lcm;
static volatile int g_in_test_pub;
static volatile int g_in_init;
static volatile long g_n_init, g_bytes_init;
static volatile int g_steady; /* after the warm-up, whether counting the tick or not */
static volatile long g_n_project, g_n_lcm_main, g_n_other_thread, g_n_test_pub;
static volatile long g_bytes_lcm_main, g_bytes_other_thread;

static void count(size_t n)
{
    if (g_in_init) {
        __sync_fetch_and_add(&g_n_init, 1);
        __sync_fetch_and_add(&g_bytes_init, (long)n);
        return;
    }
    if (!pthread_equal(pthread_self(), g_main)) {
        if (g_steady) {
            __sync_fetch_and_add(&g_n_other_thread, 1);
            __sync_fetch_and_add(&g_bytes_other_thread, (long)n);
        }
        return;
    }
    if (g_in_test_pub) {
        g_n_test_pub += g_steady;
        return;
    }
    if (!g_counting) {
        return;
    }
    if (g_in_lcm) {
        g_n_lcm_main++;
        g_bytes_lcm_main += (long)n;
    } else {
        g_n_project++;
    }
}

void *malloc(size_t n)
{
    count(n);
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t m)
{
    count(n * m);
    return __libc_calloc(n, m);
}

void *realloc(void *p, size_t n)
{
    count(n);
    return __libc_realloc(p, n);
}

int __wrap_lcm_handle(lcm_t *lcm)
{
    int r;
    g_in_lcm++;
    r = __real_lcm_handle(lcm);
    g_in_lcm--;
    return r;
}

int __wrap_lcm_publish(lcm_t *lcm, const char *channel, const void *data, unsigned int len)
{
    int r;
    g_in_lcm++;
    r = __real_lcm_publish(lcm, channel, data, len);
    g_in_lcm--;
    return r;
}

static const char *g_url = "memq://";
static cormpd_t d;
static cormpd_config_t cfg;
static uint8_t buf[TESTMSG_MAX_BYTES];
static cormp_ego_msg_t ego;
static cormp_objects_msg_t objs;
static cormp_road_msg_t road;
static cormp_command_msg_t cmd;

static void pub(int ch, int len)
{
    int r;
    g_in_test_pub = 1;
    r = lcm_publish(d.lcm, cfg.adapter.name[ch], buf, (unsigned)len);
    g_in_test_pub = 0;
    assert_int_equal(r, 0);
}

/* Let the loopback deliver what was just published (udpm is asynchronous). */
static void settle(void)
{
    struct pollfd pfd;
    struct timespec ts = {0, 2000000};
    pfd.fd = lcm_get_fileno(d.lcm);
    pfd.events = POLLIN;
    (void)poll(&pfd, 1, 50);
    if (strncmp(g_url, "memq", 4) != 0) {
        nanosleep(&ts, NULL);
    }
}

static void test_cycles_do_not_allocate(void **state)
{
    char err[512];
    int64_t t = 1700000000000000LL;
    const int warmup = 20, cycles = 200;
    int i;
    (void)state;
    g_main = pthread_self();
    cormpd_config_default(&cfg);
    snprintf(cfg.url, sizeof cfg.url, "%s", g_url);
    g_in_init = 1;
    assert_int_equal(cormpd_open(&d, &cfg, err, sizeof err), CORMP_OK);
    g_in_init = 0;

    for (i = 0; i < warmup + cycles; i++, t += 100000) {
        /* count only the daemon's tick, not this test's publishing */
        g_counting = 0;
        /* a full perception frame, a command now and then, a bad message */
        testmsg_ego(&ego, t - 5000, i + 1);
        pub(CORMP_CH_EGO, testmsg_encode_ego(&ego, buf));
        testmsg_road(&road, t - 5000, i + 1);
        pub(CORMP_CH_ROAD, testmsg_encode_road(&road, buf));
        testmsg_objects(&objs, t - 5000, i + 1, 8 + i % 8);
        if (i % 10 == 5) {
            objs.obj[3].x_m = (double)NAN; /* rejected: a fallback cycle */
        }
        pub(CORMP_CH_OBJECTS, testmsg_encode_objects(&objs, buf));
        if (i % 25 == 0) {
            testmsg_command(&cmd, t - 5000, i + 1, i % 2, (i / 25) % 3);
            pub(CORMP_CH_COMMAND, testmsg_encode_command(&cmd, buf));
        }
        settle();
        g_steady = i >= warmup;
        g_counting = g_steady;
        (void)cormpd_tick(&d, t);
    }
    g_counting = 0;
    g_steady = 0;
    printf("# cormpd_open (lcm_create, 6 subscriptions): %ld allocations, %ld bytes\n", g_n_init, g_bytes_init);
    printf("# liblcm (%s) over %d cycles each: 3-4 messages drained, 1 MANEUVER (+ STATUS at 1 Hz) published:\n"
           "#   in lcm_handle/lcm_publish on the daemon's thread: %ld allocations (%.1f per cycle, %ld bytes)\n"
           "#   in liblcm's own threads: %ld allocations (%ld bytes)\n"
           "#   project code outside LCM calls: %ld allocations\n"
           "#   (this test's own lcm_publish of the inputs, same cycles: %ld allocations)\n",
           g_url, cycles, g_n_lcm_main, (double)g_n_lcm_main / cycles, g_bytes_lcm_main, g_n_other_thread,
           g_bytes_other_thread, g_n_project, g_n_test_pub);
    assert_true(d.ad.ch[CORMP_CH_OBJECTS].received >= (uint64_t)cycles);
    assert_true(d.fallbacks >= cycles / 10);
    assert_int_equal(g_n_project, 0);
    cormpd_close(&d);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cycles_do_not_allocate),
    };
    if (argc > 1) {
        g_url = argv[1];
    }
    return cmocka_run_group_tests_name("daemon_alloc", tests, NULL, NULL);
}
