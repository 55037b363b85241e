/*
 * cormpd in-process over memq://: perception published on the daemon's own
 * LCM instance, the daemon's cycle function run with chosen times, and the
 * MANEUVER / STATUS messages it publishes received and checked.
 *
 * With argv[1] = an LCM URL (udpm) the same checks run over that URL.
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <poll.h>
#include <string.h>

#include "adapter.h"
#include "daemon.h"
#include "testmsg.h"

#define T0 1700000000000000LL /* planner time of the first tick, us */
#define PERIOD 100000LL       /* 10 Hz */

static const char *g_url = "memq://";
static cormpd_t d;
static cormpd_config_t cfg;
static uint8_t buf[TESTMSG_MAX_BYTES];
static cormp_ego_msg_t ego;
static cormp_objects_msg_t objs;
static cormp_road_msg_t road;
static cormp_command_msg_t cmd;

#define MAX_RX 64
static cormp_maneuver_msg_t rx_man[MAX_RX];
static int n_man;
static cormp_status_msg_t rx_st[MAX_RX];
static int n_st;
static uint64_t g_published; /* input messages this test published */

static void on_maneuver(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (n_man < MAX_RX && cormp_adapter_decode_maneuver(rb->data, (int)rb->data_size, &rx_man[n_man]) == CORMP_OK) {
        n_man++;
    }
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (n_st < MAX_RX && cormp_adapter_decode_status(rb->data, (int)rb->data_size, &rx_st[n_st]) == CORMP_OK) {
        n_st++;
    }
}

static int setup(void **state)
{
    char err[512];
    (void)state;
    cormpd_config_default(&cfg);
    snprintf(cfg.url, sizeof cfg.url, "%s", g_url);
    cfg.adapter.stale_us[CORMP_CH_OBJECTS] = 150000;
    assert_int_equal(cormpd_open(&d, &cfg, err, sizeof err), CORMP_OK);
    assert_non_null(lcm_subscribe(d.lcm, cfg.adapter.out_maneuver, on_maneuver, NULL));
    assert_non_null(lcm_subscribe(d.lcm, cfg.adapter.out_status, on_status, NULL));
    n_man = 0;
    n_st = 0;
    g_published = 0;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    cormpd_close(&d);
    return 0;
}

static void pub(cormp_channel_t ch, int len)
{
    assert_int_equal(lcm_publish(d.lcm, cfg.adapter.name[ch], buf, (unsigned)len), 0);
    g_published++;
}

static uint64_t inputs_received(void)
{
    uint64_t n = 0;
    int ch;
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        n += d.ad.ch[ch].received;
    }
    return n;
}

static void pub_scene(int64_t t, int64_t seq, int with_objects)
{
    testmsg_ego(&ego, t, seq);
    pub(CORMP_CH_EGO, testmsg_encode_ego(&ego, buf));
    testmsg_road(&road, t, seq);
    pub(CORMP_CH_ROAD, testmsg_encode_road(&road, buf));
    if (with_objects) {
        testmsg_objects(&objs, t, seq, 1);
        pub(CORMP_CH_OBJECTS, testmsg_encode_objects(&objs, buf));
    }
}

/* Hand pending messages to the handlers until done() (memq delivers at
 * once; udpm is asynchronous, so wait for the loopback, at most 2 s). */
static void deliver_until(int64_t t, int (*done)(void))
{
    struct pollfd pfd;
    int i;
    pfd.fd = lcm_get_fileno(d.lcm);
    pfd.events = POLLIN;
    for (i = 0; i < 200 && !done(); i++) {
        (void)poll(&pfd, 1, 10);
        (void)cormpd_drain(&d, t);
    }
}

static int g_want_man, g_want_st;
static int all_inputs_in(void)
{
    return inputs_received() >= g_published;
}
static int outputs_in(void)
{
    return n_man >= g_want_man && n_st >= g_want_st;
}

/* One daemon cycle at t, with every input published so far handed in
 * first, then deliver what it published to our handlers. */
static const cormp_maneuver_msg_t *tick(int64_t t)
{
    int64_t status_seq = d.ad.tx_seq_status;
    deliver_until(t, all_inputs_in);
    assert_int_equal(inputs_received(), g_published);
    g_want_man = n_man + 1;
    (void)cormpd_tick(&d, t);
    g_want_st = n_st + (int)(d.ad.tx_seq_status - status_seq);
    deliver_until(t, outputs_in);
    assert_int_equal(n_man, g_want_man);
    assert_int_equal(n_st, g_want_st);
    return &rx_man[n_man - 1];
}

static void test_no_input_gives_stale_fallback(void **state)
{
    const cormp_maneuver_msg_t *m;
    (void)state;
    m = tick(T0);
    assert_int_equal(m->fallback, CORMP_FB_STALE_INPUT);
    assert_int_equal(m->maneuver, CORMP_M_STOP);
    assert_int_equal(m->status, CORMP_ERR_MISSING);
    assert_int_equal(m->stale_mask, 0x0f);
    assert_int_equal(m->input_age_us[CORMP_CH_EGO], -1);
    assert_int_equal(m->seq, 1);
    /* the first tick also publishes STATUS: degraded, one fallback */
    assert_int_equal(n_st, 1);
    assert_int_equal(rx_st[0].health, 1);
    assert_int_equal(rx_st[0].fallbacks, 1);
}

static void test_valid_scene_is_planned(void **state)
{
    const cormp_maneuver_msg_t *m;
    (void)state;
    pub_scene(T0 - 20000, 1, 1);
    m = tick(T0);
    assert_int_equal(m->fallback, CORMP_FB_NONE);
    assert_int_equal(m->status, CORMP_OK);
    assert_int_equal(m->world_utime, T0 - 20000);
    assert_int_equal(m->input_age_us[CORMP_CH_OBJECTS], 20000);
    assert_true(m->maneuver >= 0 && m->maneuver < CORMP_N_MANEUVERS);
    assert_int_equal(m->eval[m->maneuver].feasible, 1);
    /* the ego is in the rightmost lane: there is no lane to change right to */
    assert_int_equal(m->eval[CORMP_M_CLR].feasible, 0);
    assert_int_equal(m->eval[CORMP_M_CLR].reject, CORMP_REJ_NO_LANE);
    assert_int_equal(m->stale_mask, 1 << CORMP_CH_SIGNALS);
}

static void test_latest_message_wins(void **state)
{
    const cormp_maneuver_msg_t *m;
    int i;
    (void)state;
    for (i = 0; i < 5; i++) {
        pub_scene(T0 - 50000 + i * 10000, i + 1, 1);
    }
    m = tick(T0);
    assert_int_equal(m->fallback, CORMP_FB_NONE);
    assert_int_equal(m->world_utime, T0 - 10000);
    assert_int_equal(d.ad.ch[CORMP_CH_OBJECTS].received, 5);
    assert_int_equal(d.ad.ch[CORMP_CH_OBJECTS].seq, 5);
}

static void test_objects_stop_fallback_within_two_cycles(void **state)
{
    const cormp_maneuver_msg_t *m = NULL;
    int64_t t = T0;
    int i, first_fb = -1;
    (void)state;
    for (i = 0; i < 5; i++, t += PERIOD) {
        pub_scene(t - 5000, i + 1, 1);
        m = tick(t);
        assert_int_equal(m->fallback, CORMP_FB_NONE);
    }
    /* objects stop; ego and road go on. The limit is 150 ms. */
    for (i = 0; i < 4; i++, t += PERIOD) {
        pub_scene(t - 5000, 10 + i, 0);
        m = tick(t);
        if (m->fallback != CORMP_FB_NONE && first_fb < 0) {
            first_fb = i;
            assert_int_equal(m->fallback, CORMP_FB_STALE_INPUT);
            assert_int_equal(m->status, CORMP_ERR_STALE);
            assert_true(m->stale_mask & (1 << CORMP_CH_OBJECTS));
            assert_false(m->stale_mask & (1 << CORMP_CH_EGO));
            assert_true(m->input_age_us[CORMP_CH_OBJECTS] > 150000);
            assert_int_equal(m->maneuver, CORMP_M_STOP);
        }
    }
    assert_true(first_fb >= 0 && first_fb <= 1);
    /* objects come back: planning resumes at once */
    pub_scene(t - 5000, 20, 1);
    m = tick(t);
    assert_int_equal(m->fallback, CORMP_FB_NONE);
}

static void test_invalid_objects_fallback_and_counted(void **state)
{
    const cormp_maneuver_msg_t *m;
    int64_t t = T0;
    (void)state;
    pub_scene(t - 5000, 1, 1);
    m = tick(t);
    assert_int_equal(m->fallback, CORMP_FB_NONE);
    t += PERIOD;
    testmsg_objects(&objs, t - 5000, 2, 2);
    objs.obj[1].x_m = (double)NAN;
    pub(CORMP_CH_OBJECTS, testmsg_encode_objects(&objs, buf));
    m = tick(t);
    assert_int_equal(m->fallback, CORMP_FB_INVALID_INPUT);
    assert_int_equal(m->status, CORMP_ERR_NOT_FINITE);
    assert_int_equal(m->maneuver, CORMP_M_STOP);
    /* the next STATUS (a second later) counts the rejection by reason */
    n_st = 0;
    t += 1000000;
    pub_scene(t - 5000, 3, 1);
    m = tick(t);
    assert_int_equal(m->fallback, CORMP_FB_NONE);
    assert_int_equal(n_st, 1);
    assert_int_equal(rx_st[0].received[CORMP_CH_OBJECTS], 3);
    assert_int_equal(rx_st[0].rejected[CORMP_CH_OBJECTS], 1);
    assert_int_equal(rx_st[0].rejected_by_reason[CORMP_CH_OBJECTS][CORMP_RX_NOT_FINITE], 1);
    assert_int_equal(rx_st[0].fallbacks, 1);
    assert_int_equal(rx_st[0].cycles, 3);
}

static void test_profile_switch_and_engage_by_command(void **state)
{
    const cormp_maneuver_msg_t *m;
    int64_t t = T0;
    (void)state;
    pub_scene(t - 5000, 1, 1);
    m = tick(t);
    assert_int_equal(m->profile, CORMP_PROFILE_REGULAR);
    assert_int_equal(m->engaged, 0);

    testmsg_command(&cmd, t, 1, 1, CORMP_PROFILE_AGGRESSIVE);
    pub(CORMP_CH_COMMAND, testmsg_encode_command(&cmd, buf));
    t += PERIOD;
    pub_scene(t - 5000, 2, 1);
    m = tick(t);
    assert_int_equal(m->profile, CORMP_PROFILE_AGGRESSIVE);
    assert_int_equal(m->engaged, 1);
    assert_int_equal(d.commands, 1);

    /* custom ranking: the weights follow it (objective first) */
    testmsg_command(&cmd, t, 2, -1, CORMP_PROFILE_CUSTOM);
    memcpy(cmd.rank, (const int8_t[6]){2, 3, 1, 4, 5, 6}, 6);
    pub(CORMP_CH_COMMAND, testmsg_encode_command(&cmd, buf));
    t += PERIOD;
    pub_scene(t - 5000, 3, 1);
    m = tick(t);
    assert_int_equal(m->profile, CORMP_PROFILE_CUSTOM);
    assert_int_equal(m->engaged, 1);
    assert_int_equal(d.params.rank[CORMP_R_OBJECTIVE], 1);

    /* a bad command is rejected by the adapter and changes nothing */
    testmsg_command(&cmd, t, 3, 0, 9);
    pub(CORMP_CH_COMMAND, testmsg_encode_command(&cmd, buf));
    t += PERIOD;
    pub_scene(t - 5000, 4, 1);
    m = tick(t);
    assert_int_equal(m->profile, CORMP_PROFILE_CUSTOM);
    assert_int_equal(m->engaged, 1);
    assert_int_equal(d.ad.ch[CORMP_CH_COMMAND].rejected[CORMP_RX_ENUM], 1);
}

static void test_status_once_per_second(void **state)
{
    int64_t t = T0;
    int i;
    (void)state;
    for (i = 0; i < 30; i++, t += PERIOD) {
        pub_scene(t - 5000, i + 1, 1);
        (void)tick(t);
    }
    /* 3 s of planner time at 10 Hz: STATUS at 0, 1, 2 s */
    assert_int_equal(n_st, 3);
    assert_int_equal(rx_st[2].cycles, 21);
    assert_int_equal(rx_st[2].health, 0);
    assert_int_equal(rx_st[2].received[CORMP_CH_EGO], 21);
    assert_true(rx_st[2].cycle_us_min <= rx_st[2].cycle_us_median);
    assert_true(rx_st[2].cycle_us_median <= rx_st[2].cycle_us_max);
    assert_int_equal(rx_st[2].seq, 3);
}

static void test_planner_time_never_goes_back(void **state)
{
    const cormp_maneuver_msg_t *m;
    (void)state;
    pub_scene(T0 - 5000, 1, 1);
    (void)tick(T0);
    /* the wall clock stepped back 1 s: the planner still sees time advance */
    m = tick(T0 - 1000000);
    assert_int_equal(m->utime, T0 + 1);
    assert_int_equal(d.clock_steps, 1);
}

#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        T(test_no_input_gives_stale_fallback),
        T(test_valid_scene_is_planned),
        T(test_latest_message_wins),
        T(test_objects_stop_fallback_within_two_cycles),
        T(test_invalid_objects_fallback_and_counted),
        T(test_profile_switch_and_engage_by_command),
        T(test_status_once_per_second),
        T(test_planner_time_never_goes_back),
    };
    if (argc > 1) {
        g_url = argv[1];
    }
    return cmocka_run_group_tests_name("daemon_memq", tests, NULL, NULL);
}
