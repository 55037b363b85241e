/*
 * cormp-echo reads an LCM log and prints each MANEUVER and STATUS so that a
 * person can tell the decision and why: the chosen maneuver, each rejected
 * maneuver's rule, the fallback reason, and the counters by reason.
 *
 *   test_echo CORMP_ECHO_BINARY
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <lcm/eventlog.h>

#include "adapter.h"
#include "testmsg.h"

static const char *g_echo;
static char g_logpath[64];
static cormp_adapter_t ad;
static cormp_output_t out;
static uint8_t buf[CORMP_MSG_MAX_BYTES];
static char text[65536];

static void write_event(lcm_eventlog_t *log, int64_t eventnum, const char *channel, int len)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.eventnum = eventnum;
    ev.timestamp = 1700000000000000LL + eventnum;
    ev.channellen = (int32_t)strlen(channel);
    ev.channel = (char *)channel;
    ev.datalen = len;
    ev.data = buf;
    assert_int_equal(lcm_eventlog_write_event(log, &ev), 0);
}

static size_t run_echo(const char *extra)
{
    char cmd[512];
    FILE *p;
    size_t n;
    snprintf(cmd, sizeof cmd, "'%s' --log '%s' %s", g_echo, g_logpath, extra);
    p = popen(cmd, "r");
    assert_non_null(p);
    n = fread(text, 1, sizeof text - 1, p);
    text[n] = '\0';
    assert_int_equal(pclose(p), 0);
    return n;
}

static int setup(void **state)
{
    cormp_adapter_config_t cfg;
    cormp_maneuver_meta_t meta;
    cormp_status_info_t info;
    lcm_eventlog_t *log;
    int fd, n;
    (void)state;

    snprintf(g_logpath, sizeof g_logpath, "/tmp/cormp-echo-XXXXXX");
    fd = mkstemp(g_logpath);
    assert_true(fd >= 0);
    close(fd);
    cormp_adapter_config_default(&cfg);
    assert_int_equal(cormp_adapter_init(&ad, &cfg), CORMP_OK);
    log = lcm_eventlog_create(g_logpath, "w");
    assert_non_null(log);

    /* a planned lane change left: CLR has no lane, KLS would collide */
    memset(&out, 0, sizeof out);
    memset(&meta, 0, sizeof meta);
    out.cycle = 7;
    out.maneuver = CORMP_M_CLL;
    out.runner_up = CORMP_M_KLD;
    out.target_lane_rel = 1;
    out.profile = CORMP_PROFILE_REGULAR;
    out.eval[CORMP_M_CLL].feasible = 1;
    out.eval[CORMP_M_CLL].value = 0.56;
    out.eval[CORMP_M_CLR].reject = CORMP_REJ_NO_LANE;
    out.eval[CORMP_M_KLS].reject = CORMP_REJ_COLLISION;
    out.eval[CORMP_M_KLD].feasible = 1;
    out.eval[CORMP_M_KLD].value = 0.40;
    meta.now_us = 1700000000000000LL;
    meta.age_us[CORMP_CH_OBJECTS] = 12000;
    meta.age_us[CORMP_CH_ROUTE] = -1;
    meta.engaged = 1;
    n = cormp_adapter_encode_maneuver(&ad, &out, &meta, buf, (int)sizeof buf);
    assert_true(n > 0);
    write_event(log, 0, "CORMP_MANEUVER", n);

    /* then the objects went stale: the fallback */
    memset(&out, 0, sizeof out);
    out.cycle = 8;
    out.maneuver = CORMP_M_STOP;
    out.fallback = CORMP_FB_STALE_INPUT;
    out.status = CORMP_ERR_STALE;
    out.runner_up = -1;
    meta.now_us += 100000;
    meta.stale_mask = 1u << CORMP_CH_OBJECTS;
    n = cormp_adapter_encode_maneuver(&ad, &out, &meta, buf, (int)sizeof buf);
    write_event(log, 1, "CORMP_MANEUVER", n);

    /* a STATUS with rejections by reason */
    ad.ch[CORMP_CH_OBJECTS].received = 40;
    ad.ch[CORMP_CH_OBJECTS].rejected[CORMP_RX_NOT_FINITE] = 3;
    memset(&info, 0, sizeof info);
    info.now_us = meta.now_us;
    info.health = 1;
    info.cycles = 8;
    info.fallbacks = 1;
    info.last_fallback = CORMP_FB_STALE_INPUT;
    n = cormp_adapter_encode_status(&ad, &info, buf, (int)sizeof buf);
    write_event(log, 2, "CORMP_STATUS", n);

    /* other traffic in the log is skipped */
    n = testmsg_encode_ego(&(cormp_ego_msg_t){.utime = 1, .seq = 1, .length_m = 4, .width_m = 2}, buf);
    write_event(log, 3, "CORMP_EGO", n);
    lcm_eventlog_destroy(log);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(g_logpath);
    return 0;
}

static void test_maneuver_is_explained(void **state)
{
    (void)state;
    run_echo("");
    assert_non_null(strstr(text, "MANEUVER seq 1 cycle 7"));
    assert_non_null(strstr(text, "  CLL  profile REGULAR engaged"));
    assert_non_null(strstr(text, "why: "));
    assert_non_null(strstr(text, "* CLL  V 0.560"));
    assert_non_null(strstr(text, "CLR  rejected: no_lane"));
    assert_non_null(strstr(text, "KLS  rejected: collision"));
    assert_non_null(strstr(text, "runner-up KLD"));
    assert_non_null(strstr(text, "objects 12.0"));
    assert_non_null(strstr(text, "route never"));
}

static void test_fallback_reason_and_status_counters(void **state)
{
    (void)state;
    run_echo("");
    assert_non_null(strstr(text, "STOP FALLBACK stale_input (stale) stale objects"));
    assert_non_null(strstr(text, "STATUS seq 1"));
    assert_non_null(strstr(text, "health degraded"));
    assert_non_null(strstr(text, "objects  received 40 rejected 3 not_finite 3"));
    assert_null(strstr(text, "CORMP_EGO"));
}

static void test_brief_is_one_line_each(void **state)
{
    char *p;
    int lines = 0;
    (void)state;
    run_echo("--brief");
    for (p = text; *p != '\0'; p++) {
        lines += *p == '\n';
    }
    assert_int_equal(lines, 3);
    run_echo("--brief --count 1");
    assert_non_null(strstr(text, "MANEUVER seq 1"));
    assert_null(strstr(text, "STATUS"));
}

/* Bad flags are refused with exit 2 and a message, not read as 0 (count
 * "x" printed everything) or cut (a 70-character channel name matched
 * another channel). */
static void test_bad_flags_refused(void **state)
{
    static const char *const bad[] = {
        "--count x", "--count 5x", "--count -1",
        "--maneuver-channel CORMP_MANEUVER_0123456789012345678901234567890123456789012345678901234567",
        "--status-channel ''",
    };
    char cmd[512];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        FILE *p;
        size_t n;
        snprintf(cmd, sizeof cmd, "'%s' --log '%s' %s 2>&1", g_echo, g_logpath, bad[i]);
        p = popen(cmd, "r");
        assert_non_null(p);
        n = fread(text, 1, sizeof text - 1, p);
        text[n] = '\0';
        assert_int_equal(WEXITSTATUS(pclose(p)), 2);
        assert_non_null(strstr(text, "cormp-echo: "));
        assert_null(strstr(text, "MANEUVER seq"));
    }
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_maneuver_is_explained),
        cmocka_unit_test(test_fallback_reason_and_status_counters),
        cmocka_unit_test(test_brief_is_one_line_each),
        cmocka_unit_test(test_bad_flags_refused),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s CORMP_ECHO_BINARY\n", argv[0]);
        return 2;
    }
    g_echo = argv[1];
    return cmocka_run_group_tests_name("cormp_echo", tests, setup, teardown);
}
