/*
 * Adapter unit tests: a valid message of every channel is accepted and
 * converted; every kind of invalid message is rejected with its reason,
 * counted, and leaves the latest valid data in place.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "adapter.h"
#include "testmsg.h"

#define T0 1000000000LL /* a receiver time, us */

static cormp_adapter_t ad;
static uint8_t buf[TESTMSG_MAX_BYTES];
static cormp_ego_msg_t ego;
static cormp_objects_msg_t objs;
static cormp_road_msg_t road;
static cormp_signals_msg_t sig;
static cormp_route_msg_t route;
static cormp_command_msg_t cmd;
static cormp_world_t world;

static int setup(void **state)
{
    cormp_adapter_config_t cfg;
    (void)state;
    cormp_adapter_config_default(&cfg);
    assert_int_equal(cormp_adapter_init(&ad, &cfg), CORMP_OK);
    return 0;
}

static cormp_status_t send_ego(int64_t now)
{
    return cormp_adapter_handle(&ad, CORMP_CH_EGO, buf, testmsg_encode_ego(&ego, buf), now);
}
static cormp_status_t send_objs(int64_t now)
{
    return cormp_adapter_handle(&ad, CORMP_CH_OBJECTS, buf, testmsg_encode_objects(&objs, buf), now);
}
static cormp_status_t send_road(int64_t now)
{
    return cormp_adapter_handle(&ad, CORMP_CH_ROAD, buf, testmsg_encode_road(&road, buf), now);
}
static cormp_status_t send_sig(int64_t now)
{
    return cormp_adapter_handle(&ad, CORMP_CH_SIGNALS, buf, testmsg_encode_signals(&sig, buf), now);
}
static cormp_status_t send_route(int64_t now)
{
    return cormp_adapter_handle(&ad, CORMP_CH_ROUTE, buf, testmsg_encode_route(&route, buf), now);
}
static cormp_status_t send_cmd(int64_t now)
{
    return cormp_adapter_handle(&ad, CORMP_CH_COMMAND, buf, testmsg_encode_command(&cmd, buf), now);
}

/* One valid message on each required channel at utime t. */
static void send_valid_scene(int64_t t, int64_t seq)
{
    testmsg_ego(&ego, t, seq);
    testmsg_objects(&objs, t, seq, 2);
    testmsg_road(&road, t, seq);
    assert_int_equal(send_ego(t), CORMP_OK);
    assert_int_equal(send_objs(t), CORMP_OK);
    assert_int_equal(send_road(t), CORMP_OK);
}

/* The rejection was counted on ch under reason r and nowhere else on ch. */
static void assert_rejected_once(int ch, int r)
{
    assert_int_equal(cormp_adapter_rejected(&ad, ch, r), 1);
    assert_int_equal(cormp_adapter_rejected(&ad, ch, -1), 1);
    assert_int_equal(ad.ch[ch].last_reason, r);
}

static void test_defaults_and_names(void **state)
{
    (void)state;
    assert_int_equal(cormp_adapter_channel_of(&ad, "CORMP_EGO"), CORMP_CH_EGO);
    assert_int_equal(cormp_adapter_channel_of(&ad, "CORMP_COMMAND"), CORMP_CH_COMMAND);
    assert_int_equal(cormp_adapter_channel_of(&ad, "CORMP_MANEUVER"), -1);
    assert_int_equal(cormp_adapter_channel_of(&ad, "nope"), -1);
    assert_string_equal(ad.cfg.out_maneuver, "CORMP_MANEUVER");
    assert_string_equal(cormp_channel_str(CORMP_CH_SIGNALS), "signals");
    assert_string_equal(cormp_rx_reason_str(CORMP_RX_FINGERPRINT), "fingerprint");
    assert_string_equal(cormp_rx_reason_str(99), "invalid");
    assert_true(cormp_adapter_size() == sizeof(cormp_adapter_t));
}

static void test_config_validation(void **state)
{
    cormp_adapter_config_t cfg;
    const char *bad = NULL;
    (void)state;
    cormp_adapter_config_default(&cfg);
    strcpy(cfg.name[CORMP_CH_ROAD], "CORMP_EGO");
    assert_int_equal(cormp_adapter_config_validate(&cfg, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "channel_road");

    cormp_adapter_config_default(&cfg);
    strcpy(cfg.out_status, "CORMP_MANEUVER");
    assert_int_equal(cormp_adapter_config_validate(&cfg, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "channel_status");

    cormp_adapter_config_default(&cfg);
    cfg.name[CORMP_CH_ROUTE][0] = '\0';
    assert_int_equal(cormp_adapter_init(&ad, &cfg), CORMP_ERR_CONFIG);
    /* refused: the adapter runs on the defaults */
    assert_int_equal(cormp_adapter_channel_of(&ad, "CORMP_ROUTE"), CORMP_CH_ROUTE);

    cormp_adapter_config_default(&cfg);
    cfg.stale_us[CORMP_CH_EGO] = -1;
    assert_int_equal(cormp_adapter_config_validate(&cfg, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "stale_ego_ms");
    assert_int_equal(cormp_adapter_config_validate(NULL, &bad), CORMP_ERR_NULL);
}

static void test_valid_scene_builds_world(void **state)
{
    uint8_t mask = 0xff;
    int64_t age[CORMP_N_CHANNELS];
    (void)state;
    send_valid_scene(T0 - 20000, 1);
    testmsg_signals(&sig, T0 - 10000, 1);
    assert_int_equal(send_sig(T0), CORMP_OK);
    testmsg_route(&route, T0 - 10000, 1);
    assert_int_equal(send_route(T0), CORMP_OK);

    assert_int_equal(cormp_adapter_build_world(&ad, T0, &world, &mask, age), CORMP_OK);
    assert_int_equal(mask, 0);
    assert_int_equal(age[CORMP_CH_EGO], 20000);
    assert_int_equal(age[CORMP_CH_SIGNALS], 10000);
    assert_int_equal(age[CORMP_CH_COMMAND], -1);
    assert_int_equal(world.utime_us, T0 - 20000);
    assert_true(world.ego.speed_mps == 20.0);
    assert_true(world.ego.length_m == 4.5);
    assert_int_equal(world.n_obj, 2);
    assert_int_equal(world.obj[1].id, 101);
    assert_true(world.obj[1].x_m == 60.0);
    assert_int_equal(world.obj[0].cls, CORMP_CLASS_CAR);
    assert_int_equal(world.n_lane, 2);
    assert_int_equal(world.lane[1].rel_index, 1);
    assert_int_equal(world.lane[0].mark_right, CORMP_MARK_ROAD_EDGE);
    assert_int_equal(world.n_light, 1);
    assert_int_equal(world.light[0].state, CORMP_LIGHT_GREEN);
    assert_int_equal(world.n_crosswalk, 1);
    assert_int_equal(world.route.valid, 1);
    assert_true(world.route.dist_to_required_m == 1000.0);
    assert_true(ad.odom_x_m == 100.0);
    assert_int_equal(cormp_adapter_received(&ad, CORMP_CH_EGO), 1);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_EGO, -1), 0);
}

static void test_missing_and_stale(void **state)
{
    uint8_t mask = 0;
    int64_t age[CORMP_N_CHANNELS];
    (void)state;
    assert_int_equal(cormp_adapter_build_world(&ad, T0, &world, &mask, age), CORMP_ERR_MISSING);
    /* ego, objects, road, signals have limits; route and command have none */
    assert_int_equal(mask, 0x0f);
    assert_int_equal(age[CORMP_CH_OBJECTS], -1);
    assert_int_equal(cormp_adapter_fallback_of(CORMP_ERR_MISSING), CORMP_FB_STALE_INPUT);

    send_valid_scene(T0, 1);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 + 300000, &world, &mask, age), CORMP_OK);
    assert_int_equal(mask, 1u << CORMP_CH_SIGNALS); /* signals never came: optional, flagged */

    /* objects stop: 1 us past the 300 ms limit */
    testmsg_ego(&ego, T0 + 200000, 2);
    assert_int_equal(send_ego(T0 + 200000), CORMP_OK);
    testmsg_road(&road, T0 + 200000, 2);
    assert_int_equal(send_road(T0 + 200000), CORMP_OK);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 + 300001, &world, &mask, age), CORMP_ERR_STALE);
    assert_int_equal(mask, (1u << CORMP_CH_OBJECTS) | (1u << CORMP_CH_SIGNALS));
    assert_int_equal(age[CORMP_CH_OBJECTS], 300001);
    assert_int_equal(world.n_obj, 0); /* stale content is not handed on */
    assert_int_equal(cormp_adapter_fallback_of(CORMP_ERR_STALE), CORMP_FB_STALE_INPUT);
}

static void test_stale_optional_signals_left_out(void **state)
{
    uint8_t mask = 0;
    (void)state;
    send_valid_scene(T0, 1);
    testmsg_signals(&sig, T0, 1);
    assert_int_equal(send_sig(T0), CORMP_OK);
    send_valid_scene(T0 + 400000, 2);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 + 500001, &world, &mask, NULL), CORMP_OK);
    assert_int_equal(mask, 1u << CORMP_CH_SIGNALS);
    assert_int_equal(world.n_light, 0);
    assert_int_equal(world.n_crosswalk, 0);
}

static void test_decode_truncated(void **state)
{
    int n;
    (void)state;
    testmsg_ego(&ego, T0, 1);
    n = testmsg_encode_ego(&ego, buf);
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_CH_EGO, buf, n - 1, T0), CORMP_ERR_DECODE);
    assert_rejected_once(CORMP_CH_EGO, CORMP_RX_DECODE);
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_CH_EGO, buf, 3, T0), CORMP_ERR_DECODE);
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_CH_EGO, NULL, 100, T0), CORMP_ERR_DECODE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_EGO, CORMP_RX_DECODE), 3);
    assert_int_equal(cormp_adapter_received(&ad, CORMP_CH_EGO), 3);
    assert_false(ad.ch[CORMP_CH_EGO].have);
}

static void test_wrong_type_is_fingerprint(void **state)
{
    int n;
    (void)state;
    testmsg_ego(&ego, T0, 1);
    n = testmsg_encode_ego(&ego, buf);
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_CH_OBJECTS, buf, n, T0), CORMP_ERR_DECODE);
    assert_rejected_once(CORMP_CH_OBJECTS, CORMP_RX_FINGERPRINT);
}

static void test_trailing_bytes_is_size(void **state)
{
    int n;
    (void)state;
    testmsg_route(&route, T0, 1);
    n = testmsg_encode_route(&route, buf);
    buf[n] = 0;
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_CH_ROUTE, buf, n + 1, T0), CORMP_ERR_DECODE);
    assert_rejected_once(CORMP_CH_ROUTE, CORMP_RX_SIZE);
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_CH_ROUTE, buf, CORMP_MSG_MAX_BYTES + 1, T0),
                     CORMP_ERR_DECODE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_ROUTE, CORMP_RX_SIZE), 2);
}

static void test_counts_over_capacity(void **state)
{
    (void)state;
    testmsg_objects(&objs, T0, 1, 2);
    objs.n_obj = 65;
    assert_int_equal(send_objs(T0), CORMP_ERR_CAPACITY);
    objs.n_obj = -1;
    assert_int_equal(send_objs(T0), CORMP_ERR_CAPACITY);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, CORMP_RX_COUNT), 2);

    testmsg_road(&road, T0, 1);
    road.n_lane = 9;
    assert_int_equal(send_road(T0), CORMP_ERR_CAPACITY);
    assert_rejected_once(CORMP_CH_ROAD, CORMP_RX_COUNT);

    testmsg_signals(&sig, T0, 1);
    sig.n_crosswalk = 5;
    assert_int_equal(send_sig(T0), CORMP_ERR_CAPACITY);
    assert_rejected_once(CORMP_CH_SIGNALS, CORMP_RX_COUNT);
}

static void test_not_finite(void **state)
{
    (void)state;
    testmsg_ego(&ego, T0, 1);
    ego.speed_mps = (double)NAN;
    assert_int_equal(send_ego(T0), CORMP_ERR_NOT_FINITE);
    assert_rejected_once(CORMP_CH_EGO, CORMP_RX_NOT_FINITE);

    testmsg_objects(&objs, T0, 1, 3);
    objs.obj[2].vy_mps = (double)INFINITY;
    assert_int_equal(send_objs(T0), CORMP_ERR_NOT_FINITE);
    assert_rejected_once(CORMP_CH_OBJECTS, CORMP_RX_NOT_FINITE);

    /* a NaN beyond n_obj is not looked at */
    testmsg_objects(&objs, T0, 1, 3);
    objs.obj[10].x_m = (double)NAN;
    assert_int_equal(send_objs(T0), CORMP_OK);

    testmsg_road(&road, T0, 1);
    road.lane[1].c[3] = -(double)INFINITY;
    assert_int_equal(send_road(T0), CORMP_ERR_NOT_FINITE);
    testmsg_route(&route, T0, 1);
    route.dist_to_required_m = (double)NAN;
    assert_int_equal(send_route(T0), CORMP_ERR_NOT_FINITE);
    testmsg_signals(&sig, T0, 1);
    sig.light[0].stop_line_x_m = (double)NAN;
    assert_int_equal(send_sig(T0), CORMP_ERR_NOT_FINITE);
}

static void test_enums_out_of_range(void **state)
{
    (void)state;
    testmsg_objects(&objs, T0, 1, 1);
    objs.obj[0].cls = 7;
    assert_int_equal(send_objs(T0), CORMP_ERR_ENUM);
    assert_rejected_once(CORMP_CH_OBJECTS, CORMP_RX_ENUM);

    testmsg_road(&road, T0, 1);
    road.lane[0].mark_left = 5;
    assert_int_equal(send_road(T0), CORMP_ERR_ENUM);
    testmsg_road(&road, T0, 1);
    road.lane[1].type = -1;
    assert_int_equal(send_road(T0), CORMP_ERR_ENUM);
    testmsg_road(&road, T0, 1);
    road.lane[1].restricted = 2;
    assert_int_equal(send_road(T0), CORMP_ERR_ENUM);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_ROAD, CORMP_RX_ENUM), 3);

    testmsg_signals(&sig, T0, 1);
    sig.light[0].state = 4;
    assert_int_equal(send_sig(T0), CORMP_ERR_ENUM);
    testmsg_route(&route, T0, 1);
    route.valid = 2;
    assert_int_equal(send_route(T0), CORMP_ERR_ENUM);
    testmsg_command(&cmd, T0, 1, 2, -1);
    assert_int_equal(send_cmd(T0), CORMP_ERR_ENUM);
    testmsg_command(&cmd, T0, 1, -1, 4);
    assert_int_equal(send_cmd(T0), CORMP_ERR_ENUM);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_COMMAND, CORMP_RX_ENUM), 2);
    assert_int_equal(cormp_adapter_take_command(&ad, NULL), 0);
}

static void test_values_out_of_range(void **state)
{
    (void)state;
    testmsg_ego(&ego, T0, 1);
    ego.speed_mps = -0.1;
    assert_int_equal(send_ego(T0), CORMP_ERR_RANGE);
    testmsg_ego(&ego, T0, 1);
    ego.width_m = 0.0;
    assert_int_equal(send_ego(T0), CORMP_ERR_RANGE);
    testmsg_ego(&ego, T0, 1);
    ego.heading_rad = 3.5;
    assert_int_equal(send_ego(T0), CORMP_ERR_RANGE);
    testmsg_ego(&ego, T0, 1);
    ego.speed_mps = 150.0; /* beyond the plausibility bound the core also applies */
    assert_int_equal(send_ego(T0), CORMP_ERR_RANGE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_EGO, CORMP_RX_RANGE), 4);

    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[1].exist_prob = 1.5;
    assert_int_equal(send_objs(T0), CORMP_ERR_RANGE);
    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[0].id = -4;
    assert_int_equal(send_objs(T0), CORMP_ERR_RANGE);
    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[0].pos_std_m = -1.0;
    assert_int_equal(send_objs(T0), CORMP_ERR_RANGE);
    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[1].vx_mps = 1e6;
    assert_int_equal(send_objs(T0), CORMP_ERR_RANGE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, CORMP_RX_RANGE), 4);

    testmsg_road(&road, T0, 1);
    road.lane[0].x_end_m = road.lane[0].x_start_m;
    assert_int_equal(send_road(T0), CORMP_ERR_RANGE);
    testmsg_road(&road, T0, 1);
    road.lane[1].speed_limit_mps = 0.0;
    assert_int_equal(send_road(T0), CORMP_ERR_RANGE);
    testmsg_road(&road, T0, 1);
    road.lane[1].width_m = 1e-307; /* no lane is that narrow */
    assert_int_equal(send_road(T0), CORMP_ERR_RANGE);
    testmsg_road(&road, T0, 1);
    road.lane[0].c[3] = 5e303; /* a centre line that leaves the number range */
    assert_int_equal(send_road(T0), CORMP_ERR_RANGE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_ROAD, CORMP_RX_RANGE), 4);

    testmsg_signals(&sig, T0, 1);
    sig.crosswalk[0].y_left_m = sig.crosswalk[0].y_right_m;
    assert_int_equal(send_sig(T0), CORMP_ERR_RANGE);
    testmsg_route(&route, T0, 1);
    route.dist_to_required_m = -1.0;
    assert_int_equal(send_route(T0), CORMP_ERR_RANGE);

    /* custom ranking that is not a permutation */
    testmsg_command(&cmd, T0, 1, -1, CORMP_PROFILE_CUSTOM);
    memcpy(cmd.rank, (const int8_t[6]){1, 2, 3, 4, 5, 5}, 6);
    assert_int_equal(send_cmd(T0), CORMP_ERR_RANGE);
    assert_rejected_once(CORMP_CH_COMMAND, CORMP_RX_RANGE);
}

/* One bound of the core's world validation, checked on both sides of it
 * through the adapter and through cormp_world_validate on the same field:
 * the adapter must refuse exactly what the core refuses. */
enum { K_EGO, K_OBJ, K_LANE, K_LIGHT, K_XWALK };
typedef struct {
    int kind;
    size_t msg_off, world_off;
    double value;
    int ok;
} bound_case_t;
#define BC(kind, mt, wt, field, v, ok) {kind, offsetof(mt, field), offsetof(wt, field), v, ok}
#define BE(f, v, ok) BC(K_EGO, cormp_ego_msg_t, cormp_ego_t, f, v, ok)
#define BO(f, v, ok) BC(K_OBJ, cormp_object_msg_t, cormp_object_t, f, v, ok)
#define BL(f, v, ok) BC(K_LANE, cormp_lane_msg_t, cormp_lane_t, f, v, ok)
#define BS(f, v, ok) BC(K_LIGHT, cormp_light_msg_t, cormp_light_t, f, v, ok)
#define BX(f, v, ok) BC(K_XWALK, cormp_crosswalk_msg_t, cormp_crosswalk_t, f, v, ok)

static const bound_case_t k_bounds[] = {
    BE(speed_mps, 100.0, 1), BE(speed_mps, 100.01, 0), BE(length_m, 30.0, 1), BE(length_m, 30.01, 0),
    BE(width_m, 5.0, 1), BE(width_m, 5.01, 0), BE(heading_rad, 3.2, 1), BE(heading_rad, -3.21, 0),
    BE(accel_mps2, -50.0, 1), BE(accel_mps2, 50.01, 0), BE(lat_offset_m, 20.0, 1), BE(lat_offset_m, -20.01, 0),
    BO(length_m, 50.0, 1), BO(length_m, 50.01, 0), BO(width_m, 10.0, 1), BO(width_m, 10.01, 0),
    BO(pos_std_m, 50.0, 1), BO(pos_std_m, 50.01, 0), BO(x_m, 1e4, 1), BO(x_m, -10000.1, 0),
    BO(y_m, -1e4, 1), BO(y_m, 10000.1, 0), BO(vx_mps, -150.0, 1), BO(vx_mps, 150.01, 0),
    BO(vy_mps, 150.0, 1), BO(vy_mps, -150.01, 0),
    BL(width_m, CORMP_LANE_WIDTH_MIN_M, 1), BL(width_m, 0.999, 0), BL(width_m, CORMP_LANE_WIDTH_MAX_M, 1),
    BL(width_m, 10.001, 0), BL(speed_limit_mps, CORMP_SPEED_LIMIT_MIN_MPS, 1), BL(speed_limit_mps, 0.99, 0),
    BL(speed_limit_mps, 1.8e-312, 0), /* the fuzz input of F9 */
    BL(speed_limit_mps, CORMP_SPEED_LIMIT_MAX_MPS, 1), BL(speed_limit_mps, 100.01, 0),
    BL(c[0], CORMP_LANE_C0_MAX, 1), BL(c[0], -1000.1, 0), BL(c[1], -CORMP_LANE_C1_MAX, 1), BL(c[1], 1.001, 0),
    BL(c[2], CORMP_LANE_C2_MAX, 1), BL(c[2], -0.0501, 0), BL(c[3], -CORMP_LANE_C3_MAX, 1), BL(c[3], 0.0101, 0),
    BL(x_start_m, -1e4, 1), BL(x_start_m, -10000.1, 0), BL(x_end_m, 1e4, 1), BL(x_end_m, 10000.1, 0),
    BS(stop_line_x_m, -1e4, 1), BS(stop_line_x_m, 10000.1, 0),
    BX(x_near_m, -1e4, 1), BX(x_near_m, -10000.1, 0), BX(x_far_m, 1e4, 1), BX(x_far_m, 10000.1, 0),
    BX(y_right_m, -1e4, 1), BX(y_right_m, -10000.1, 0), BX(y_left_m, 1e4, 1), BX(y_left_m, 10000.1, 0),
};

static void test_bounds_are_the_cores(void **state)
{
    static cormp_world_t w;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof k_bounds / sizeof k_bounds[0]; i++) {
        const bound_case_t *b = &k_bounds[i];
        char *mf, *wf;
        cormp_status_t st;
        setup(NULL);
        send_valid_scene(T0, 1);
        testmsg_signals(&sig, T0, 1);
        assert_int_equal(send_sig(T0), CORMP_OK);
        assert_int_equal(cormp_adapter_build_world(&ad, T0, &w, NULL, NULL), CORMP_OK);
        assert_int_equal(cormp_world_validate(&w), CORMP_OK);
        /* the core on the world with the field changed */
        switch (b->kind) {
        case K_EGO:
            wf = (char *)&w.ego;
            break;
        case K_OBJ:
            wf = (char *)&w.obj[0];
            break;
        case K_LANE:
            wf = (char *)&w.lane[0];
            break;
        case K_LIGHT:
            wf = (char *)&w.light[0];
            break;
        default:
            wf = (char *)&w.crosswalk[0];
            break;
        }
        memcpy(wf + b->world_off, &b->value, sizeof b->value);
        assert_int_equal(cormp_world_validate(&w), b->ok ? CORMP_OK : CORMP_ERR_RANGE);
        /* the adapter on the message with the same field changed */
        switch (b->kind) {
        case K_EGO:
            testmsg_ego(&ego, T0 + 1000, 2);
            mf = (char *)&ego;
            break;
        case K_OBJ:
            testmsg_objects(&objs, T0 + 1000, 2, 2);
            mf = (char *)&objs.obj[0];
            break;
        case K_LANE:
            testmsg_road(&road, T0 + 1000, 2);
            mf = (char *)&road.lane[0];
            break;
        default:
            testmsg_signals(&sig, T0 + 1000, 2);
            mf = b->kind == K_LIGHT ? (char *)&sig.light[0] : (char *)&sig.crosswalk[0];
            break;
        }
        memcpy(mf + b->msg_off, &b->value, sizeof b->value);
        switch (b->kind) {
        case K_EGO:
            st = send_ego(T0 + 1000);
            break;
        case K_OBJ:
            st = send_objs(T0 + 1000);
            break;
        case K_LANE:
            st = send_road(T0 + 1000);
            break;
        default:
            st = send_sig(T0 + 1000);
            break;
        }
        assert_int_equal(st, b->ok ? CORMP_OK : CORMP_ERR_RANGE);
        if (b->ok) {
            assert_int_equal(cormp_adapter_build_world(&ad, T0 + 2000, &w, NULL, NULL), CORMP_OK);
            assert_int_equal(cormp_world_validate(&w), CORMP_OK);
        }
    }
}

static void test_utime_must_increase(void **state)
{
    (void)state;
    testmsg_ego(&ego, T0, 1);
    assert_int_equal(send_ego(T0), CORMP_OK);
    testmsg_ego(&ego, T0, 2); /* same utime, newer seq */
    assert_int_equal(send_ego(T0), CORMP_ERR_TIME);
    testmsg_ego(&ego, T0 - 1, 3);
    assert_int_equal(send_ego(T0), CORMP_ERR_TIME);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_EGO, CORMP_RX_UTIME), 2);
    /* old data does not make the channel invalid: the latest accepted is newer */
    assert_false(ad.ch[CORMP_CH_EGO].invalid);
    assert_int_equal(ad.ch[CORMP_CH_EGO].seq, 1);
}

static void test_seq_must_increase_and_may_restart_after_stale(void **state)
{
    (void)state;
    testmsg_ego(&ego, T0, 7);
    assert_int_equal(send_ego(T0), CORMP_OK);
    testmsg_ego(&ego, T0 + 1000, 7);
    assert_int_equal(send_ego(T0 + 1000), CORMP_ERR_SEQUENCE);
    testmsg_ego(&ego, T0 + 2000, 1);
    assert_int_equal(send_ego(T0 + 2000), CORMP_ERR_SEQUENCE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_EGO, CORMP_RX_SEQ), 2);
    /* the publisher restarted: after the 300 ms limit its seq 1 is accepted */
    testmsg_ego(&ego, T0 + 400000, 1);
    assert_int_equal(send_ego(T0 + 400000), CORMP_OK);
    assert_int_equal(ad.ch[CORMP_CH_EGO].seq, 1);

    /* the command channel has no staleness limit: a restart after 1 s */
    testmsg_command(&cmd, T0, 50, 1, -1);
    assert_int_equal(send_cmd(T0), CORMP_OK);
    testmsg_command(&cmd, T0 + 500000, 1, 0, -1);
    assert_int_equal(send_cmd(T0 + 500000), CORMP_ERR_SEQUENCE);
    testmsg_command(&cmd, T0 + 1500000, 1, 0, -1);
    assert_int_equal(send_cmd(T0 + 1500000), CORMP_OK);
}

static void test_future_utime(void **state)
{
    (void)state;
    testmsg_ego(&ego, T0 + 1000001, 1);
    assert_int_equal(send_ego(T0), CORMP_ERR_TIME);
    assert_rejected_once(CORMP_CH_EGO, CORMP_RX_FUTURE);
    testmsg_ego(&ego, T0 + 1000000, 2); /* exactly at the limit: fine */
    assert_int_equal(send_ego(T0), CORMP_OK);
}

/* A utime of zero or below is no time (LCM utimes count from the epoch):
 * refused at the door as UTIME, so no age is ever computed from it. */
static void test_non_positive_utime_refused(void **state)
{
    uint8_t mask = 0;
    int64_t age[CORMP_N_CHANNELS];
    (void)state;
    testmsg_command(&cmd, INT64_MIN + 59604, 1, 1, -1); /* the fuzz input of the age overflow */
    assert_int_equal(send_cmd(T0), CORMP_ERR_TIME);
    assert_rejected_once(CORMP_CH_COMMAND, CORMP_RX_UTIME);
    assert_int_equal(cormp_adapter_take_command(&ad, NULL), 0);
    testmsg_ego(&ego, 0, 1);
    assert_int_equal(send_ego(T0), CORMP_ERR_TIME);
    testmsg_ego(&ego, -1, 2);
    assert_int_equal(send_ego(T0), CORMP_ERR_TIME);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_EGO, CORMP_RX_UTIME), 2);
    /* never accepted: the channel is missing, not fresh */
    assert_int_equal(cormp_adapter_build_world(&ad, T0, &world, &mask, age), CORMP_ERR_MISSING);
    assert_int_equal(age[CORMP_CH_EGO], -1);
    assert_int_equal(age[CORMP_CH_COMMAND], -1);
    assert_true(mask & (1u << CORMP_CH_EGO));
    testmsg_ego(&ego, 1, 3); /* the smallest real time is accepted */
    assert_int_equal(send_ego(T0), CORMP_OK);
}

/* Ages never overflow: at a clock far from the message's utime they
 * saturate, and an absurd age is stale, never fresh. */
static void test_absurd_age_is_stale(void **state)
{
    uint8_t mask = 0;
    int64_t age[CORMP_N_CHANNELS];
    (void)state;
    /* the receiver's clock near INT64_MAX: the future check does not overflow */
    testmsg_ego(&ego, 1, 1);
    assert_int_equal(send_ego(INT64_MAX), CORMP_OK);
    testmsg_objects(&objs, 1, 1, 2);
    assert_int_equal(send_objs(INT64_MAX), CORMP_OK);
    testmsg_road(&road, 1, 1);
    assert_int_equal(send_road(INT64_MAX), CORMP_OK);
    testmsg_ego(&ego, INT64_MAX, 2);
    assert_int_equal(send_ego(1000), CORMP_ERR_TIME);
    assert_int_equal(ad.ch[CORMP_CH_EGO].last_reason, CORMP_RX_FUTURE);
    /* planning at a clock before the epoch: now - utime would overflow */
    assert_int_equal(cormp_adapter_build_world(&ad, INT64_MIN, &world, &mask, age), CORMP_ERR_STALE);
    assert_int_equal(age[CORMP_CH_EGO], INT64_MIN);
    assert_true(mask & (1u << CORMP_CH_EGO));
    assert_int_equal(cormp_adapter_build_world(&ad, INT64_MAX, &world, &mask, age), CORMP_ERR_STALE);
    assert_int_equal(age[CORMP_CH_OBJECTS], INT64_MAX - 1);

    /* a clock that went back 2 s (more than max_future_us): stale too */
    setup(NULL);
    send_valid_scene(T0, 1);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 - 999999, &world, &mask, age), CORMP_OK);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 - 2000000, &world, &mask, age), CORMP_ERR_STALE);
    assert_int_equal(age[CORMP_CH_ROAD], -2000000);
    assert_int_equal(mask, 0x0f);
}

static void test_duplicate_ids(void **state)
{
    (void)state;
    testmsg_objects(&objs, T0, 1, 5);
    objs.obj[4].id = objs.obj[1].id;
    assert_int_equal(send_objs(T0), CORMP_ERR_DUPLICATE);
    assert_rejected_once(CORMP_CH_OBJECTS, CORMP_RX_DUPLICATE_ID);

    testmsg_road(&road, T0, 1);
    road.lane[1].rel_index = 0; /* two ego lanes */
    assert_int_equal(send_road(T0), CORMP_ERR_DUPLICATE);
    testmsg_road(&road, T0, 1);
    road.lane[1].id = road.lane[0].id;
    assert_int_equal(send_road(T0), CORMP_ERR_DUPLICATE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_ROAD, CORMP_RX_DUPLICATE_ID), 2);
}

/* An object with several faults gets the first reason of: not finite,
 * enum, range (a negative class or id included). */
static void test_object_reason_order(void **state)
{
    (void)state;
    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[1].cls = -3;
    assert_int_equal(send_objs(T0), CORMP_ERR_ENUM);
    objs.obj[1].heading_rad = (double)NAN;
    assert_int_equal(send_objs(T0), CORMP_ERR_NOT_FINITE);

    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[0].id = -1;
    objs.obj[0].cls = 9;
    assert_int_equal(send_objs(T0), CORMP_ERR_ENUM);
    objs.obj[0].width_m = (double)-INFINITY;
    assert_int_equal(send_objs(T0), CORMP_ERR_NOT_FINITE);

    testmsg_objects(&objs, T0, 1, 2);
    objs.obj[1].cls = CORMP_CLASS_COUNT;
    objs.obj[1].length_m = -1.0;
    assert_int_equal(send_objs(T0), CORMP_ERR_ENUM);
    objs.obj[1].cls = CORMP_CLASS_TRUCK;
    assert_int_equal(send_objs(T0), CORMP_ERR_RANGE);

    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, CORMP_RX_ENUM), 3);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, CORMP_RX_NOT_FINITE), 2);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, CORMP_RX_RANGE), 1);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, -1), 6);
}

/* A full list: 64 distinct ids are accepted even when they all share a
 * hash slot of the adapter's id set (ids 2^23 apart), and one repeated id
 * is found wherever the two are, first and last included. */
static void test_duplicate_ids_full_list(void **state)
{
    int i;
    (void)state;
    testmsg_objects(&objs, T0, 1, CORMP_MAX_OBJECTS);
    for (i = 0; i < CORMP_MAX_OBJECTS; i++) {
        objs.obj[i].id = i * (1 << 23);
    }
    assert_int_equal(send_objs(T0), CORMP_OK);
    assert_int_equal(cormp_adapter_build_world(&ad, T0, &world, NULL, NULL), CORMP_ERR_MISSING);
    assert_int_equal(world.n_obj, CORMP_MAX_OBJECTS);
    assert_int_equal(world.obj[63].id, 63u << 23);

    objs.seq = 2;
    objs.utime = T0 + 1;
    objs.obj[63].id = objs.obj[0].id;
    assert_int_equal(send_objs(T0 + 1), CORMP_ERR_DUPLICATE);
    assert_rejected_once(CORMP_CH_OBJECTS, CORMP_RX_DUPLICATE_ID);

    testmsg_objects(&objs, T0 + 2, 3, CORMP_MAX_OBJECTS);
    objs.obj[40].id = objs.obj[17].id;
    assert_int_equal(send_objs(T0 + 2), CORMP_ERR_DUPLICATE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_OBJECTS, CORMP_RX_DUPLICATE_ID), 2);
}

/* A shorter list replaces a longer one: the world holds the new objects
 * and nothing of the old ones after them. */
static void test_shorter_list_leaves_nothing_behind(void **state)
{
    static const cormp_object_t zero;
    int i;
    (void)state;
    send_valid_scene(T0, 1);
    testmsg_objects(&objs, T0 + 1000, 2, 5);
    assert_int_equal(send_objs(T0 + 1000), CORMP_OK);
    testmsg_objects(&objs, T0 + 2000, 3, 1);
    objs.obj[0].x_m = -40.0;
    assert_int_equal(send_objs(T0 + 2000), CORMP_OK);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 + 2000, &world, NULL, NULL), CORMP_OK);
    assert_int_equal(world.n_obj, 1);
    assert_true(world.obj[0].x_m == -40.0);
    for (i = 1; i < CORMP_MAX_OBJECTS; i++) {
        assert_memory_equal(&world.obj[i], &zero, sizeof zero);
    }
}

static void test_no_ego_lane(void **state)
{
    (void)state;
    testmsg_road(&road, T0, 1);
    road.lane[0].rel_index = -1;
    assert_int_equal(send_road(T0), CORMP_ERR_NO_EGO_LANE);
    testmsg_road(&road, T0, 1);
    road.n_lane = 0;
    assert_int_equal(send_road(T0), CORMP_ERR_NO_EGO_LANE);
    assert_int_equal(cormp_adapter_rejected(&ad, CORMP_CH_ROAD, CORMP_RX_NO_EGO_LANE), 2);
}

static void test_unknown_channel(void **state)
{
    (void)state;
    testmsg_ego(&ego, T0, 1);
    assert_int_equal(cormp_adapter_handle(&ad, -1, buf, testmsg_encode_ego(&ego, buf), T0), CORMP_ERR_RANGE);
    assert_int_equal(cormp_adapter_handle(&ad, CORMP_N_CHANNELS, buf, 8, T0), CORMP_ERR_RANGE);
    assert_int_equal(ad.unknown_channel, 2);
    assert_int_equal(cormp_adapter_received(&ad, CORMP_CH_EGO), 0);
}

static void test_rejected_message_keeps_latest_but_blocks_planning(void **state)
{
    uint8_t mask = 0;
    cormp_status_t st;
    (void)state;
    send_valid_scene(T0, 1);
    testmsg_objects(&objs, T0 + 50000, 2, 3);
    objs.obj[0].exist_prob = (double)NAN;
    assert_int_equal(send_objs(T0 + 50000), CORMP_ERR_NOT_FINITE);
    st = cormp_adapter_build_world(&ad, T0 + 60000, &world, &mask, NULL);
    assert_int_equal(st, CORMP_ERR_NOT_FINITE);
    assert_int_equal(cormp_adapter_fallback_of(st), CORMP_FB_INVALID_INPUT);
    assert_int_equal(world.n_obj, 2); /* the latest valid objects, not the bad ones */
    assert_int_equal(mask, 1u << CORMP_CH_SIGNALS);

    /* the next valid message clears it */
    testmsg_objects(&objs, T0 + 100000, 3, 3);
    assert_int_equal(send_objs(T0 + 100000), CORMP_OK);
    assert_int_equal(cormp_adapter_build_world(&ad, T0 + 110000, &world, &mask, NULL), CORMP_OK);
    assert_int_equal(world.n_obj, 3);
    assert_int_equal(cormp_adapter_received(&ad, CORMP_CH_OBJECTS), 3);
    assert_int_equal(ad.ch[CORMP_CH_OBJECTS].accepted, 2);
}

static void test_command_taken_once_newest_wins(void **state)
{
    cormp_adapter_command_t c;
    (void)state;
    testmsg_command(&cmd, T0, 1, 1, CORMP_PROFILE_AGGRESSIVE);
    assert_int_equal(send_cmd(T0), CORMP_OK);
    testmsg_command(&cmd, T0 + 1, 2, -1, CORMP_PROFILE_CUSTOM);
    memcpy(cmd.rank, (const int8_t[6]){6, 5, 4, 3, 2, 1}, 6);
    assert_int_equal(send_cmd(T0 + 1), CORMP_OK);
    assert_int_equal(cormp_adapter_take_command(&ad, &c), 1);
    assert_int_equal(c.engage, -1);
    assert_int_equal(c.profile, CORMP_PROFILE_CUSTOM);
    assert_int_equal(c.rank[0], 6);
    assert_int_equal(c.rank[5], 1);
    assert_int_equal(cormp_adapter_take_command(&ad, &c), 0);
}

static void test_encode_maneuver_round_trip(void **state)
{
    static cormp_output_t out;
    static cormp_maneuver_msg_t m;
    cormp_maneuver_meta_t meta;
    int n, i;
    (void)state;
    memset(&out, 0, sizeof out);
    memset(&meta, 0, sizeof meta);
    out.cycle = 42;
    out.world_utime_us = T0 - 5;
    out.maneuver = CORMP_M_CLL;
    out.fallback = CORMP_FB_NONE;
    out.profile = CORMP_PROFILE_AGGRESSIVE;
    out.runner_up = CORMP_M_KLS;
    out.target_lane_rel = 1;
    out.target_lane_id = 2;
    out.margin = 0.125;
    out.eval[CORMP_M_CLR].reject = CORMP_REJ_NO_LANE;
    out.eval[CORMP_M_CLL].feasible = 1;
    out.eval[CORMP_M_CLL].mu[CORMP_R_SAFETY] = 0.75;
    out.eval[CORMP_M_CLL].value = 0.5;
    out.eval[CORMP_M_CLL].ctrl_y_m[3] = 3.5;
    meta.now_us = T0;
    meta.stale_mask = 0x08;
    meta.engaged = 1;
    meta.compute_us = 123;
    for (i = 0; i < CORMP_N_CHANNELS; i++) {
        meta.age_us[i] = i * 10;
    }
    n = cormp_adapter_encode_maneuver(&ad, &out, &meta, buf, CORMP_MANEUVER_MAX_BYTES);
    assert_true(n > 0);
    assert_int_equal(cormp_maneuver_msg_t_decode(buf, 0, n, &m), n);
    assert_int_equal(m.utime, T0);
    assert_int_equal(m.seq, 1);
    assert_int_equal(m.cycle, 42);
    assert_int_equal(m.world_utime, T0 - 5);
    assert_int_equal(m.maneuver, CORMP_M_CLL);
    assert_int_equal(m.runner_up, CORMP_M_KLS);
    assert_int_equal(m.profile, CORMP_PROFILE_AGGRESSIVE);
    assert_int_equal(m.stale_mask, 0x08);
    assert_int_equal(m.engaged, 1);
    assert_int_equal(m.compute_us, 123);
    assert_int_equal(m.input_age_us[5], 50);
    assert_int_equal(m.eval[CORMP_M_CLR].reject, CORMP_REJ_NO_LANE);
    assert_int_equal(m.eval[CORMP_M_CLL].feasible, 1);
    assert_true(m.eval[CORMP_M_CLL].mu[CORMP_R_SAFETY] == 0.75);
    assert_true(m.eval[CORMP_M_CLL].ctrl_y_m[3] == 3.5);
    assert_true(m.margin == 0.125);
    /* the next one counts on; a buffer too small is refused */
    assert_true(cormp_adapter_encode_maneuver(&ad, &out, &meta, buf, CORMP_MANEUVER_MAX_BYTES) > 0);
    assert_int_equal(cormp_maneuver_msg_t_decode(buf, 0, n, &m), n);
    assert_int_equal(m.seq, 2);
    assert_int_equal(cormp_adapter_encode_maneuver(&ad, &out, &meta, buf, n - 1), CORMP_ERR_CAPACITY);
    assert_int_equal(cormp_adapter_encode_maneuver(&ad, NULL, &meta, buf, n), CORMP_ERR_NULL);
}

static void test_decode_outputs_for_tools(void **state)
{
    static cormp_output_t out, back;
    static cormp_maneuver_msg_t m;
    static cormp_status_msg_t st;
    cormp_maneuver_meta_t meta;
    cormp_status_info_t info;
    int n;
    (void)state;
    memset(&out, 0, sizeof out);
    memset(&meta, 0, sizeof meta);
    out.cycle = 9;
    out.maneuver = CORMP_M_KLD;
    out.runner_up = -1;
    out.target_lane_id = 7;
    out.weights[CORMP_R_SAFETY] = 0.4;
    out.eval[CORMP_M_CLL].reject = CORMP_REJ_SOLID_LINE;
    out.eval[CORMP_M_KLD].feasible = 1;
    out.eval[CORMP_M_KLD].state[CORMP_R_COMFORT] = CORMP_S_THREATENED;
    n = cormp_adapter_encode_maneuver(&ad, &out, &meta, buf, CORMP_MANEUVER_MAX_BYTES);
    assert_int_equal(cormp_adapter_decode_maneuver(buf, n, &m), CORMP_OK);
    cormp_adapter_maneuver_to_output(&m, &back);
    assert_int_equal(back.cycle, 9);
    assert_int_equal(back.maneuver, CORMP_M_KLD);
    assert_int_equal(back.runner_up, -1);
    assert_int_equal(back.target_lane_id, 7);
    assert_true(back.weights[CORMP_R_SAFETY] == 0.4);
    assert_int_equal(back.eval[CORMP_M_CLL].reject, CORMP_REJ_SOLID_LINE);
    assert_int_equal(back.eval[CORMP_M_KLD].state[CORMP_R_COMFORT], CORMP_S_THREATENED);
    /* wrong type, truncated, trailing bytes */
    assert_int_equal(cormp_adapter_decode_status(buf, n, &st), CORMP_ERR_DECODE);
    assert_int_equal(cormp_adapter_decode_maneuver(buf, n - 1, &m), CORMP_ERR_DECODE);
    buf[n] = 0;
    assert_int_equal(cormp_adapter_decode_maneuver(buf, n + 1, &m), CORMP_ERR_DECODE);
    memset(&info, 0, sizeof info);
    info.overruns = 4;
    n = cormp_adapter_encode_status(&ad, &info, buf, CORMP_STATUS_MAX_BYTES);
    assert_int_equal(cormp_adapter_decode_status(buf, n, &st), CORMP_OK);
    assert_int_equal(st.overruns, 4);
    assert_int_equal(cormp_adapter_decode_maneuver(buf, n, &m), CORMP_ERR_DECODE);
}

static void test_encode_status_counters(void **state)
{
    static cormp_status_msg_t m;
    cormp_status_info_t info;
    int n;
    (void)state;
    send_valid_scene(T0, 1);
    testmsg_objects(&objs, T0 + 1, 2, 70);
    assert_int_equal(send_objs(T0 + 1), CORMP_ERR_CAPACITY);
    testmsg_objects(&objs, T0 + 2, 3, 1);
    objs.obj[0].cls = 9;
    assert_int_equal(send_objs(T0 + 2), CORMP_ERR_ENUM);
    memset(&info, 0, sizeof info);
    info.now_us = T0 + 3;
    info.health = 1;
    info.cycles = 10;
    info.fallbacks = 2;
    info.overruns = 1;
    info.cycle_us_min = 5;
    info.cycle_us_median = 7;
    info.cycle_us_max = 50;
    n = cormp_adapter_encode_status(&ad, &info, buf, CORMP_STATUS_MAX_BYTES);
    assert_true(n > 0);
    assert_int_equal(cormp_status_msg_t_decode(buf, 0, n, &m), n);
    assert_int_equal(m.seq, 1);
    assert_int_equal(m.health, 1);
    assert_int_equal(m.cycles, 10);
    assert_int_equal(m.fallbacks, 2);
    assert_int_equal(m.overruns, 1);
    assert_int_equal(m.received[CORMP_CH_OBJECTS], 3);
    assert_int_equal(m.rejected[CORMP_CH_OBJECTS], 2);
    assert_int_equal(m.rejected_by_reason[CORMP_CH_OBJECTS][CORMP_RX_COUNT], 1);
    assert_int_equal(m.rejected_by_reason[CORMP_CH_OBJECTS][CORMP_RX_ENUM], 1);
    assert_int_equal(m.received[CORMP_CH_EGO], 1);
    assert_int_equal(m.rejected[CORMP_CH_EGO], 0);
    assert_int_equal(m.cycle_us_max, 50);
}

/* Deterministic xorshift: same mutations on every run. */
static uint64_t g_rng = 0x9e3779b97f4a7c15ull;
static uint32_t rnd(void)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 7;
    g_rng ^= g_rng << 17;
    return (uint32_t)(g_rng >> 32);
}

/* Hostile bytes: valid messages of every channel with random bit flips,
 * byte overwrites and truncations, on random channels. Nothing crashes,
 * every message is counted once, and whatever the adapter accepts the
 * core's own validation accepts too. */
static void test_mutated_messages_are_counted_and_safe(void **state)
{
    static uint8_t orig[TESTMSG_MAX_BYTES];
    uint64_t handed[CORMP_N_CHANNELS] = {0};
    int64_t t = T0;
    int i, ch, k, accepted = 0;
    (void)state;
    send_valid_scene(t, 1);
    for (i = 0; i < 20000; i++) {
        int len, kind = (int)(rnd() % 6), flips;
        t += 1000;
        switch (kind) {
        case 0:
            testmsg_ego(&ego, t, i + 2);
            len = testmsg_encode_ego(&ego, orig);
            break;
        case 1:
            testmsg_objects(&objs, t, i + 2, (int)(rnd() % 65));
            len = testmsg_encode_objects(&objs, orig);
            break;
        case 2:
            testmsg_road(&road, t, i + 2);
            len = testmsg_encode_road(&road, orig);
            break;
        case 3:
            testmsg_signals(&sig, t, i + 2);
            len = testmsg_encode_signals(&sig, orig);
            break;
        case 4:
            testmsg_route(&route, t, i + 2);
            len = testmsg_encode_route(&route, orig);
            break;
        default:
            testmsg_command(&cmd, t, i + 2, 1, (int)(rnd() % 4));
            len = testmsg_encode_command(&cmd, orig);
            break;
        }
        memcpy(buf, orig, (size_t)len);
        /* mostly mutate the payload, sometimes the fingerprint too */
        flips = (int)(rnd() % 4);
        for (k = 0; k < flips; k++) {
            int at = (int)(rnd() % (uint32_t)len);
            if (rnd() % 2) {
                buf[at] ^= (uint8_t)(1u << (rnd() % 8));
            } else {
                buf[at] = (uint8_t)rnd();
            }
        }
        if (rnd() % 8 == 0) {
            len = (int)(rnd() % (uint32_t)(len + 1));
        }
        ch = (rnd() % 10 == 0) ? (int)(rnd() % CORMP_N_CHANNELS) : kind;
        handed[ch]++;
        if (cormp_adapter_handle(&ad, ch, buf, len, t) == CORMP_OK) {
            accepted++;
            if (ch <= CORMP_CH_ROAD && cormp_adapter_build_world(&ad, t, &world, NULL, NULL) == CORMP_OK) {
                assert_int_equal(cormp_world_validate(&world), CORMP_OK);
            }
        }
    }
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        assert_int_equal(cormp_adapter_received(&ad, ch), handed[ch] + (ch <= CORMP_CH_ROAD ? 1 : 0));
        assert_int_equal(ad.ch[ch].accepted + cormp_adapter_rejected(&ad, ch, -1), cormp_adapter_received(&ad, ch));
    }
    /* the mutations were not all harmless, nor all fatal */
    assert_true(accepted > 1000);
    assert_true(accepted < 19000);
}

#define T(f) cmocka_unit_test_setup(f, setup)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_defaults_and_names),
        T(test_config_validation),
        T(test_valid_scene_builds_world),
        T(test_missing_and_stale),
        T(test_stale_optional_signals_left_out),
        T(test_decode_truncated),
        T(test_wrong_type_is_fingerprint),
        T(test_trailing_bytes_is_size),
        T(test_counts_over_capacity),
        T(test_not_finite),
        T(test_enums_out_of_range),
        T(test_values_out_of_range),
        T(test_utime_must_increase),
        T(test_seq_must_increase_and_may_restart_after_stale),
        T(test_bounds_are_the_cores),
        T(test_future_utime),
        T(test_non_positive_utime_refused),
        T(test_absurd_age_is_stale),
        T(test_duplicate_ids),
        T(test_duplicate_ids_full_list),
        T(test_object_reason_order),
        T(test_shorter_list_leaves_nothing_behind),
        T(test_no_ego_lane),
        T(test_unknown_channel),
        T(test_rejected_message_keeps_latest_but_blocks_planning),
        T(test_command_taken_once_newest_wins),
        T(test_encode_maneuver_round_trip),
        T(test_encode_status_counters),
        T(test_decode_outputs_for_tools),
        T(test_mutated_messages_are_counted_and_safe),
    };
    return cmocka_run_group_tests_name("lcm_adapter", tests, NULL, NULL);
}
