/*
 * Seed writer: writes the seed corpora of every harness into
 *   <out>/<harness>/<name>
 * (usage: cormp-fuzz-seeds OUT_DIR [EXAMPLE_INI]). The seeds are small
 * valid inputs plus one of each kind of damage the readers must reject, so
 * the fuzzer starts from the interesting paths instead of finding the LCM
 * fingerprints by chance. Deterministic: the same files every run.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "adapter.h"
#include "msgs.h"

#define T0_US 1000000000000LL
#define SEED_UTIME (T0_US + 40000) /* accepted by fuzz_adapter: after T0, before now + 1 s */

static const char *g_out;
static uint8_t g_buf[CORMP_MSG_MAX_BYTES + 64];
static int g_files;

static void mkdir_p(const char *dir)
{
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "seeds: cannot create %s: %s\n", dir, strerror(errno));
        exit(1);
    }
}

static void put(const char *harness, const char *name, const void *data, size_t len)
{
    char path[512];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", g_out, harness);
    mkdir_p(path);
    snprintf(path, sizeof path, "%s/%s/%s", g_out, harness, name);
    f = fopen(path, "wb");
    if (f == NULL || (len > 0 && fwrite(data, 1, len, f) != len) || fclose(f) != 0) {
        fprintf(stderr, "seeds: cannot write %s\n", path);
        exit(1);
    }
    g_files++;
}

/* ---- adapter channels ---- */

static const char *const k_harness[CORMP_N_CHANNELS] = {
    "adapter_ego", "adapter_objects", "adapter_road", "adapter_signals", "adapter_route", "adapter_command",
};

static void put_msg(int ch, const char *name, int n)
{
    if (n < 0) {
        fprintf(stderr, "seeds: encode %s/%s failed\n", k_harness[ch], name);
        exit(1);
    }
    put(k_harness[ch], name, g_buf, (size_t)n);
}

static void adapter_seeds(void)
{
    static cormp_ego_msg_t ego;
    static cormp_objects_msg_t obj;
    static cormp_road_msg_t road;
    static cormp_signals_msg_t sig;
    static cormp_route_msg_t route;
    static cormp_command_msg_t cmd;
    const int cap = (int)sizeof g_buf;
    int ch, n;

    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        n = cormp_msgs_encode_channel(ch, SEED_UTIME, 2, g_buf, cap);
        put_msg(ch, "valid", n);
        put_msg(ch, "truncated", n / 2);
        g_buf[n] = 0;
        put_msg(ch, "trailing_byte", n + 1);
        g_buf[0] ^= 0x55;
        put_msg(ch, "bad_fingerprint", n);
        n = cormp_msgs_encode_channel(ch, SEED_UTIME, 1, g_buf, cap);
        put_msg(ch, "old_seq", n);
        n = cormp_msgs_encode_channel(ch, T0_US, 2, g_buf, cap);
        put_msg(ch, "old_utime", n);
        n = cormp_msgs_encode_channel(ch, T0_US + 5000000, 2, g_buf, cap);
        put_msg(ch, "future", n);
    }

    cormp_msgs_ego(&ego, SEED_UTIME, 2);
    ego.speed_mps = (double)NAN;
    put_msg(0, "nan_speed", cormp_ego_msg_t_encode(g_buf, 0, cap, &ego));
    cormp_msgs_ego(&ego, SEED_UTIME, 2);
    ego.width_m = -1.0;
    put_msg(0, "negative_width", cormp_ego_msg_t_encode(g_buf, 0, cap, &ego));
    cormp_msgs_ego(&ego, SEED_UTIME, 2);
    ego.speed_mps = 0.0;
    put_msg(0, "standstill", cormp_ego_msg_t_encode(g_buf, 0, cap, &ego));

    cormp_msgs_objects(&obj, SEED_UTIME, 2, 64);
    put_msg(1, "full", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    cormp_msgs_objects(&obj, SEED_UTIME, 2, 0);
    put_msg(1, "empty", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    cormp_msgs_objects(&obj, SEED_UTIME, 2, 6);
    obj.n_obj = 65;
    put_msg(1, "count_over", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    obj.n_obj = -1;
    put_msg(1, "count_negative", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    cormp_msgs_objects(&obj, SEED_UTIME, 2, 6);
    obj.obj[3].id = obj.obj[1].id;
    put_msg(1, "duplicate_id", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    cormp_msgs_objects(&obj, SEED_UTIME, 2, 6);
    obj.obj[2].cls = 7;
    put_msg(1, "bad_class", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    cormp_msgs_objects(&obj, SEED_UTIME, 2, 6);
    obj.obj[0].x_m = (double)INFINITY;
    put_msg(1, "inf_x", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));
    cormp_msgs_objects(&obj, SEED_UTIME, 2, 3);
    obj.obj[1].x_m = 8.0; /* right beside the ego, same lane */
    obj.obj[1].y_m = 0.0;
    obj.obj[1].vx_mps = 0.0;
    put_msg(1, "stopped_ahead", cormp_objects_msg_t_encode(g_buf, 0, cap, &obj));

    cormp_msgs_road(&road, SEED_UTIME, 2);
    road.lane[1].rel_index = 2;
    put_msg(2, "no_ego_lane", cormp_road_msg_t_encode(g_buf, 0, cap, &road));
    cormp_msgs_road(&road, SEED_UTIME, 2);
    road.n_lane = 9;
    put_msg(2, "count_over", cormp_road_msg_t_encode(g_buf, 0, cap, &road));
    cormp_msgs_road(&road, SEED_UTIME, 2);
    road.lane[0].mark_left = 2;
    road.lane[2].type = 3;
    road.lane[1].x_end_m = 40.0;
    put_msg(2, "solid_shoulder_end", cormp_road_msg_t_encode(g_buf, 0, cap, &road));
    cormp_msgs_road(&road, SEED_UTIME, 2);
    road.lane[2].x_start_m = road.lane[2].x_end_m;
    put_msg(2, "empty_span", cormp_road_msg_t_encode(g_buf, 0, cap, &road));

    cormp_msgs_signals(&sig, SEED_UTIME, 2, 1);
    put_msg(3, "red", cormp_signals_msg_t_encode(g_buf, 0, cap, &sig));
    cormp_msgs_signals(&sig, SEED_UTIME, 2, 2);
    sig.light[0].stop_line_x_m = 20.0;
    put_msg(3, "amber_close", cormp_signals_msg_t_encode(g_buf, 0, cap, &sig));
    cormp_msgs_signals(&sig, SEED_UTIME, 2, 4);
    put_msg(3, "bad_state", cormp_signals_msg_t_encode(g_buf, 0, cap, &sig));
    cormp_msgs_signals(&sig, SEED_UTIME, 2, 3);
    sig.n_crosswalk = 5;
    put_msg(3, "crosswalk_count_over", cormp_signals_msg_t_encode(g_buf, 0, cap, &sig));

    cormp_msgs_route(&route, SEED_UTIME, 2);
    route.dist_to_required_m = -1.0;
    put_msg(4, "negative_distance", cormp_route_msg_t_encode(g_buf, 0, cap, &route));
    cormp_msgs_route(&route, SEED_UTIME, 2);
    route.ap_lane_rel = 1;
    route.dist_to_required_m = 50.0;
    put_msg(4, "urgent_left", cormp_route_msg_t_encode(g_buf, 0, cap, &route));

    cormp_msgs_command(&cmd, SEED_UTIME, 2, 1, 3);
    put_msg(5, "custom_rank", cormp_command_msg_t_encode(g_buf, 0, cap, &cmd));
    cmd.rank[0] = cmd.rank[1];
    put_msg(5, "rank_not_permutation", cormp_command_msg_t_encode(g_buf, 0, cap, &cmd));
    cormp_msgs_command(&cmd, SEED_UTIME, 2, 2, -1);
    put_msg(5, "bad_engage", cormp_command_msg_t_encode(g_buf, 0, cap, &cmd));
}

/* ---- output decoders: a real MANEUVER and STATUS from one planned cycle ---- */

static void outputs_seeds(void)
{
    static cormp_adapter_t ad;
    static cormp_ctx_t ctx;
    static cormp_world_t world;
    static cormp_output_t out;
    cormp_adapter_config_t cfg;
    cormp_params_t p;
    cormp_maneuver_meta_t meta;
    cormp_status_info_t info;
    uint8_t mask = 0;
    int64_t age[CORMP_N_CHANNELS];
    int ch, n;
    cormp_status_t st;

    cormp_adapter_config_default(&cfg);
    cormp_params_default(&p);
    if (cormp_adapter_init(&ad, &cfg) != CORMP_OK || cormp_init(&ctx, &p) != CORMP_OK) {
        fprintf(stderr, "seeds: init failed\n");
        exit(1);
    }
    for (ch = 0; ch < CORMP_CH_COMMAND; ch++) {
        n = cormp_msgs_encode_channel(ch, T0_US, 1, g_buf, (int)sizeof g_buf);
        st = cormp_adapter_handle(&ad, ch, g_buf, n, T0_US);
        if (st != CORMP_OK) {
            fprintf(stderr, "seeds: channel %d refused (%s)\n", ch, cormp_status_str(st));
            exit(1);
        }
    }
    st = cormp_adapter_build_world(&ad, T0_US + 1000, &world, &mask, age);
    if (st != CORMP_OK) {
        fprintf(stderr, "seeds: no world (%s)\n", cormp_status_str(st));
        exit(1);
    }
    st = cormp_step(&ctx, &world, T0_US + 1000, &out);
    memset(&meta, 0, sizeof meta);
    meta.now_us = T0_US + 1000;
    memcpy(meta.age_us, age, sizeof age);
    g_buf[0] = 0;
    n = cormp_adapter_encode_maneuver(&ad, &out, &meta, g_buf + 1, CORMP_MANEUVER_MAX_BYTES);
    put("outputs", st == CORMP_OK ? "maneuver" : "maneuver_fallback", g_buf, (size_t)n + 1);
    cormp_fallback(&ctx, T0_US + 2000, CORMP_FB_STALE_INPUT, &out);
    meta.stale_mask = 0x3;
    n = cormp_adapter_encode_maneuver(&ad, &out, &meta, g_buf + 1, CORMP_MANEUVER_MAX_BYTES);
    put("outputs", "maneuver_stale", g_buf, (size_t)n + 1);
    memset(&info, 0, sizeof info);
    info.now_us = T0_US + 2000;
    info.cycles = 2;
    info.fallbacks = 1;
    g_buf[0] = 1;
    n = cormp_adapter_encode_status(&ad, &info, g_buf + 1, CORMP_STATUS_MAX_BYTES);
    put("outputs", "status", g_buf, (size_t)n + 1);
}

/* ---- pipeline: the byte layout read by fuzz_pipeline.c ---- */

static uint8_t g_pl[8192];
static size_t g_pn;

static void pu8(unsigned v)
{
    g_pl[g_pn++] = (uint8_t)v;
}

static void pdbl(double x, double lo, double hi)
{
    double f = (x - lo) / (hi - lo) * (double)0xFFEFu;
    unsigned v = f <= 0.0 ? 0u : (f >= (double)0xFFEFu ? 0xFFEFu : (unsigned)(f + 0.5));
    pu8(v >> 8);
    pu8(v & 0xFFu);
}

static void pspecial(unsigned code)
{
    pu8(0xFFu);
    pu8(0xF0u + code);
}

/* A three-lane road, n cars, an optional light; cycles steps of 100 ms. */
static void pipeline_world(int n_obj, int light, unsigned profile_cfg, int nan_obj)
{
    int i;
    g_pn = 0;
    pu8(profile_cfg);
    pu8(5); /* 6 cycles */
    pdbl(25.0, -5.0, 60.0);
    pdbl(0.0, -10.0, 10.0);
    pdbl(0.0, -1.0, 1.0);
    pdbl(0.1, -4.0, 4.0);
    pdbl(0.0, -3.5, 3.5);
    pdbl(4.6, -1.0, 20.0);
    pdbl(1.9, -1.0, 4.0);
    pu8(3);
    for (i = 0; i < 3; i++) {
        pu8((unsigned)(18 + i)); /* id 10 + i */
        pu8((unsigned)(9 + i));  /* rel -1, 0, +1 */
        pdbl(3.5 * (double)(i - 1) - 0.1, -20.0, 20.0);
        pdbl(0.0, -0.5, 0.5);
        pdbl(0.0, -0.01, 0.01);
        pdbl(0.0, -1e-4, 1e-4);
        pdbl(-100.0, -300.0, 100.0);
        pdbl(300.0, -100.0, 500.0);
        pdbl(3.5, -1.0, 6.0);
        pu8(i == 2 ? 4u : 1u);
        pu8(i == 0 ? 4u : 1u);
        pdbl(33.3, -1.0, 60.0);
        pu8(0);
        pu8(0);
    }
    pu8((unsigned)n_obj);
    for (i = 0; i < n_obj; i++) {
        int lane = i % 3 - 1, slot = i / 3;
        pu8((unsigned)(100 + i));
        pu8(1);
        if (i == nan_obj) {
            pspecial(0);
        } else {
            pdbl((slot % 2 == 0 ? 1.0 : -1.0) * (25.0 + 15.0 * (double)(slot / 2)), -200.0, 300.0);
        }
        pdbl(3.5 * (double)lane, -20.0, 20.0);
        pdbl(0.0, -3.5, 3.5);
        pdbl(20.0 + (double)(i % 4) * 2.0, -60.0, 60.0);
        pdbl(0.0, -10.0, 10.0);
        pdbl(4.5, -1.0, 25.0);
        pdbl(1.8, -1.0, 4.0);
        pdbl(0.9, -0.1, 1.1);
        pdbl(0.3, -0.5, 5.0);
    }
    pu8(light ? 1u : 0u);
    if (light) {
        pu8(19); /* lane 11: the ego lane */
        pu8((unsigned)light);
        pdbl(60.0, -50.0, 300.0);
    }
    pu8(light ? 1u : 0u);
    if (light) {
        pdbl(62.0, -50.0, 300.0);
        pdbl(66.0, -50.0, 300.0);
        pdbl(-6.0, -20.0, 20.0);
        pdbl(6.0, -20.0, 20.0);
    }
    pu8(1);                    /* route valid */
    pu8(9);                    /* a-priori lane -1 */
    pdbl(600.0, -100.0, 5000.0);
    for (i = 0; i < 6; i++) {  /* per cycle: time step code 10 (100 ms), lateral drift */
        pu8(10);
        pdbl(0.0, -0.5, 0.5);
    }
}

static void pipeline_seeds(void)
{
    pipeline_world(0, 0, 0, -1);
    put("pipeline", "empty_road", g_pl, g_pn);
    pipeline_world(6, 0, 0, -1);
    put("pipeline", "six_cars", g_pl, g_pn);
    pipeline_world(24, 0, 3, -1); /* aggressive profile */
    put("pipeline", "dense_aggressive", g_pl, g_pn);
    pipeline_world(64, 0, 7, -1); /* custom ranking */
    put("pipeline", "full_custom", g_pl, g_pn);
    pipeline_world(3, 1, 5, -1); /* red light, fuel-efficient */
    put("pipeline", "red_light", g_pl, g_pn);
    pipeline_world(3, 2, 0, -1); /* amber */
    put("pipeline", "amber_light", g_pl, g_pn);
    pipeline_world(6, 0, 9, 2); /* NaN position: rejected, STOP fallback */
    put("pipeline", "nan_object", g_pl, g_pn);
}

/* ---- config: the example file and damaged ones ---- */

static void config_seeds(const char *example)
{
    static char text[65536];
    static const char *const k_small[][2] = {
        {"minimal", "[daemon]\nrate_hz = 20\n"},
        {"custom_rank", "[planner]\nprofile = custom\nrank = 6,5,4,3,2,1\n"},
        {"unknown_key", "[planner]\nfoo = 1\n"},
        {"unknown_section", "[nope]\nrate_hz = 1\n"},
        {"bad_number", "[daemon]\nrate_hz = 1e400\n"},
        {"nan", "[planner]\nhorizon_s = nan\n"},
        {"out_of_range", "[daemon]\nrate_hz = 51\n"},
        {"no_section", "rate_hz = 10\n"},
        {"syntax", "[daemon\nrate_hz\n"},
        {"same_channels", "[lcm]\nchannel_ego = X\nchannel_road = X\n"},
        {"long_url", "[lcm]\nurl = udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152&"
                     "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"
                     "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"
                     "xxxxxxxxxxxxxxxxxxxxxxxxxxx\n"},
        {"stale_and_bools", "[inputs]\nstale_ego_ms = 100\nrequire_signals = yes\nrequire_route = 0\n"
                            "max_future_ms = 0\n"},
        {"queue", "[lcm]\nqueue_capacity = 0\n"},
    };
    size_t i;
    if (example != NULL) {
        FILE *f = fopen(example, "rb");
        size_t n;
        if (f == NULL) {
            fprintf(stderr, "seeds: cannot read %s\n", example);
            exit(1);
        }
        n = fread(text, 1, sizeof text - 1, f);
        (void)fclose(f);
        put("config", "example", text, n);
    }
    for (i = 0; i < sizeof k_small / sizeof k_small[0]; i++) {
        put("config", k_small[i][0], k_small[i][1], strlen(k_small[i][1]));
    }
}

/* ---- event logs ---- */

static uint8_t g_log[65536];
static size_t g_ln;

static void lbe(uint64_t v, int bytes)
{
    int i;
    for (i = bytes - 1; i >= 0; i--) {
        g_log[g_ln++] = (uint8_t)(v >> (8 * i));
    }
}

static void lrec(int64_t eventnum, int64_t utime, const char *channel, const void *data, int len)
{
    size_t cl = strlen(channel);
    lbe(0xEDA1DA01u, 4);
    lbe((uint64_t)eventnum, 8);
    lbe((uint64_t)utime, 8);
    lbe(cl, 4);
    lbe((uint64_t)(uint32_t)len, 4);
    memcpy(g_log + g_ln, channel, cl);
    g_ln += cl;
    memcpy(g_log + g_ln, data, (size_t)len);
    g_ln += (size_t)len;
}

static void log_scene(int cycles)
{
    static const char *const k_names[] = {"CORMP_EGO", "CORMP_OBJECTS", "CORMP_ROAD", "CORMP_SIGNALS",
                                          "CORMP_ROUTE"};
    static uint8_t msg[8192];
    int c, ch, ev = 0;
    g_ln = 0;
    for (c = 0; c < cycles; c++) {
        int64_t t = T0_US + (int64_t)c * 100000;
        for (ch = 0; ch < 5; ch++) {
            if (ch == 1 && g_ln + 6000 > sizeof g_log) {
                continue;
            }
            int n = cormp_msgs_encode_channel(ch, t, c + 1, msg, (int)sizeof msg);
            lrec(ev++, t + ch, k_names[ch], msg, n);
        }
    }
}

static void eventlog_seeds(void)
{
    static uint8_t copy[65536];
    size_t n;
    log_scene(2);
    put("eventlog", "two_cycles", g_log, g_ln);
    n = g_ln;
    memcpy(copy, g_log, n);
    put("eventlog", "cut_off", copy, n - 100);
    memcpy(g_log, "garbage!garbage!", 16); /* damaged first header */
    put("eventlog", "garbage_head", g_log, n);
    g_ln = 0;
    lrec(0, T0_US, "CORMP_EGO", "x", 1);
    lrec(1, T0_US - 5, "SOMETHING_ELSE", "abcdefgh", 8);
    lbe(0xEDA1DA01u, 4);
    lbe(2, 8);
    lbe((uint64_t)T0_US, 8);
    lbe(9, 4);
    lbe(300000, 4); /* oversize announced, file ends */
    memcpy(g_log + g_ln, "CORMP_EGO", 9);
    g_ln += 9;
    put("eventlog", "backwards_oversize", g_log, g_ln);
    put("eventlog", "sync_only", "\xED\xA1\xDA\x01", 4);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s OUT_DIR [EXAMPLE_INI]\n", argv[0]);
        return 2;
    }
    g_out = argv[1];
    mkdir_p(g_out);
    adapter_seeds();
    outputs_seeds();
    pipeline_seeds();
    config_seeds(argc > 2 ? argv[2] : NULL);
    eventlog_seeds();
    printf("seeds: %d files in %s\n", g_files, g_out);
    return 0;
}
