/*
 * Fuzz one input channel of the LCM adapter: the input is the raw message
 * bytes of channel FUZZ_CHANNEL (0 ego .. 5 command, compiled once per
 * channel), handed to cormp_adapter_handle() the way the daemon's LCM
 * callback and the log player do.
 *
 * Before the message, the adapter holds a valid scene (ego, objects, road,
 * signals, route accepted at T0), so an accepted fuzz message goes on through
 * cormp_adapter_build_world(), cormp_step() and the MANEUVER/STATUS encoders.
 *
 * Checked besides memory safety and UB:
 *  - counters: received = accepted + sum of rejected, per channel;
 *  - a rejection has a reason, and the status matches it;
 *  - the same bytes handed in twice are never accepted twice (UTIME or SEQ);
 *  - a world the adapter says may be planned on passes the core's own
 *    validation (the adapter is at least as strict as the core);
 *  - the planner output meets its contract; encoded outputs decode again.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapter.h"
#include "harness.h"
#include "msgs.h"

#ifndef FUZZ_CHANNEL
#error "compile with -DFUZZ_CHANNEL=<cormp_channel_t>"
#endif

#define T0_US 1000000000000LL /* preloaded scene utime */
#define NOW_US (T0_US + 50000) /* receiver time of the fuzz message */

static cormp_adapter_t g_ad;
static cormp_ctx_t g_ctx;
static cormp_world_t g_world;
static cormp_output_t g_out;
static cormp_params_t g_params;
static uint8_t g_buf[CORMP_MSG_MAX_BYTES];
static cormp_maneuver_msg_t g_man;
static cormp_status_msg_t g_stat;

static void check_counters(const cormp_adapter_t *ad)
{
    int ch, r;
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        uint64_t sum = 0;
        for (r = 0; r < CORMP_N_RX_REASONS; r++) {
            sum += ad->ch[ch].rejected[r];
        }
        FUZZ_CHECK(ad->ch[ch].received == ad->ch[ch].accepted + sum, "channel %d: received %llu accepted %llu "
                   "rejected %llu", ch, (unsigned long long)ad->ch[ch].received,
                   (unsigned long long)ad->ch[ch].accepted, (unsigned long long)sum);
        FUZZ_CHECK(cormp_adapter_rejected(ad, ch, -1) == sum, "cormp_adapter_rejected(%d, -1)", ch);
    }
}

/* Which part of a world the core rejects, printed before the abort. */
static void explain_reject(const cormp_world_t *w)
{
    static cormp_world_t t;
    int i;
    t = *w;
    t.n_obj = 0;
    t.n_light = 0;
    t.n_crosswalk = 0;
    t.route.valid = 0;
    fprintf(stderr, "ego+road alone: %s\n", cormp_status_str(cormp_world_validate(&t)));
    fprintf(stderr, "ego speed %g accel %g yaw %g lat %g heading %g length %g width %g\n", w->ego.speed_mps,
            w->ego.accel_mps2, w->ego.yaw_rate_rps, w->ego.lat_offset_m, w->ego.heading_rad, w->ego.length_m,
            w->ego.width_m);
    for (i = 0; i < w->n_lane && i < CORMP_MAX_LANES; i++) {
        const cormp_lane_t *l = &w->lane[i];
        fprintf(stderr, "lane %d id %d rel %d c %g %g %g %g x %g..%g width %g limit %g\n", i, l->id, l->rel_index,
                l->c[0], l->c[1], l->c[2], l->c[3], l->x_start_m, l->x_end_m, l->width_m, l->speed_limit_mps);
    }
    for (i = 0; i < w->n_obj && i < CORMP_MAX_OBJECTS; i++) {
        const cormp_object_t *o = &w->obj[i];
        t = *w;
        t.n_obj = 1;
        t.obj[0] = *o;
        if (cormp_world_validate(&t) != CORMP_OK) {
            fprintf(stderr, "object %d rejected: x %g y %g vx %g vy %g length %g width %g std %g\n", i, o->x_m,
                    o->y_m, o->vx_mps, o->vy_mps, o->length_m, o->width_m, o->pos_std_m);
        }
    }
    for (i = 0; i < w->n_light && i < CORMP_MAX_LIGHTS; i++) {
        fprintf(stderr, "light %d stop line %g\n", i, w->light[i].stop_line_x_m);
    }
    for (i = 0; i < w->n_crosswalk && i < CORMP_MAX_CROSSWALKS; i++) {
        fprintf(stderr, "crosswalk %d x %g..%g y %g..%g\n", i, w->crosswalk[i].x_near_m, w->crosswalk[i].x_far_m,
                w->crosswalk[i].y_right_m, w->crosswalk[i].y_left_m);
    }
}

static void preload(void)
{
    cormp_adapter_config_t cfg;
    int ch;
    cormp_adapter_config_default(&cfg);
    FUZZ_CHECK(cormp_adapter_init(&g_ad, &cfg) == CORMP_OK, "adapter init");
    for (ch = 0; ch < CORMP_CH_COMMAND; ch++) {
        int n = cormp_msgs_encode_channel(ch, T0_US, 1, g_buf, (int)sizeof g_buf);
        FUZZ_CHECK(n > 0, "encode seed message %d", ch);
        FUZZ_CHECK(cormp_adapter_handle(&g_ad, ch, g_buf, n, T0_US) == CORMP_OK, "preload channel %d", ch);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const int ch = FUZZ_CHANNEL;
    int len = size > (size_t)CORMP_MSG_MAX_BYTES + 1 ? CORMP_MSG_MAX_BYTES + 1 : (int)size;
    uint64_t acc0, rej0;
    cormp_status_t st, bst;
    uint8_t mask = 0;
    int64_t age[CORMP_N_CHANNELS];
    cormp_maneuver_meta_t meta;
    cormp_status_info_t info;
    cormp_adapter_command_t cmd;
    int n;

    preload();
    acc0 = g_ad.ch[ch].accepted;
    rej0 = cormp_adapter_rejected(&g_ad, ch, -1);

    st = cormp_adapter_handle(&g_ad, ch, data, len, NOW_US);
    check_counters(&g_ad);
    if (st == CORMP_OK) {
        FUZZ_CHECK(g_ad.ch[ch].accepted == acc0 + 1, "accepted not counted");
        FUZZ_CHECK(g_ad.ch[ch].have == 1 && g_ad.ch[ch].invalid == 0, "accepted but have %u invalid %u",
                   g_ad.ch[ch].have, g_ad.ch[ch].invalid);
        /* The very same bytes again: old data, never accepted twice. */
        st = cormp_adapter_handle(&g_ad, ch, data, len, NOW_US + 1000);
        FUZZ_CHECK(st != CORMP_OK, "the same message was accepted twice");
        FUZZ_CHECK(g_ad.ch[ch].last_reason == CORMP_RX_UTIME || g_ad.ch[ch].last_reason == CORMP_RX_SEQ,
                   "repeat rejected for %s", cormp_rx_reason_str(g_ad.ch[ch].last_reason));
        check_counters(&g_ad);
    } else {
        int r = g_ad.ch[ch].last_reason;
        FUZZ_CHECK(st < 0, "status %d", (int)st);
        FUZZ_CHECK(r >= 0 && r < CORMP_N_RX_REASONS, "last_reason %d", r);
        FUZZ_CHECK(cormp_adapter_rejected(&g_ad, ch, -1) == rej0 + 1, "rejection not counted");
        FUZZ_CHECK(g_ad.ch[ch].rejected[r] >= 1, "reason %s not counted", cormp_rx_reason_str(r));
    }

    if (cormp_adapter_take_command(&g_ad, &cmd)) {
        FUZZ_CHECK(cmd.engage >= -1 && cmd.engage <= 1, "command engage %d", cmd.engage);
        FUZZ_CHECK(cmd.profile >= -1 && cmd.profile < CORMP_PROFILE_COUNT, "command profile %d", cmd.profile);
    }

    /* The world at the next cycle, and a planning step on it. */
    cormp_params_default(&g_params);
    FUZZ_CHECK(cormp_init(&g_ctx, &g_params) == CORMP_OK, "core init");
    bst = cormp_adapter_build_world(&g_ad, NOW_US + 2000, &g_world, &mask, age);
    if (bst == CORMP_OK) {
        cormp_status_t vst = cormp_world_validate(&g_world);
        if (vst != CORMP_OK || getenv("CORMP_FUZZ_DUMP") != NULL) {
            explain_reject(&g_world);
        }
        FUZZ_CHECK(vst == CORMP_OK, "adapter built a world the core rejects: %s", cormp_status_str(vst));
        st = cormp_step(&g_ctx, &g_world, NOW_US + 2000, &g_out);
        cormp_fuzz_check_output(&g_out, st, &g_params);
    } else {
        FUZZ_CHECK(cormp_adapter_fallback_of(bst) != CORMP_FB_NONE, "no fallback reason for %s",
                   cormp_status_str(bst));
        cormp_fallback(&g_ctx, NOW_US + 2000, cormp_adapter_fallback_of(bst), &g_out);
        FUZZ_CHECK(g_out.fallback != CORMP_FB_NONE, "fallback output without a reason");
    }

    memset(&meta, 0, sizeof meta);
    meta.now_us = NOW_US + 2000;
    meta.stale_mask = mask;
    memcpy(meta.age_us, age, sizeof meta.age_us);
    n = cormp_adapter_encode_maneuver(&g_ad, &g_out, &meta, g_buf, CORMP_MANEUVER_MAX_BYTES);
    FUZZ_CHECK(n > 0 && n <= CORMP_MANEUVER_MAX_BYTES, "encode MANEUVER: %d", n);
    FUZZ_CHECK(cormp_adapter_decode_maneuver(g_buf, n, &g_man) == CORMP_OK, "MANEUVER does not decode");
    FUZZ_CHECK(g_man.fallback == (int8_t)g_out.fallback && g_man.maneuver == (int8_t)g_out.maneuver &&
                   g_man.stale_mask == (int8_t)mask,
               "MANEUVER round trip");

    memset(&info, 0, sizeof info);
    info.now_us = NOW_US + 2000;
    n = cormp_adapter_encode_status(&g_ad, &info, g_buf, CORMP_STATUS_MAX_BYTES);
    FUZZ_CHECK(n > 0 && n <= CORMP_STATUS_MAX_BYTES, "encode STATUS: %d", n);
    FUZZ_CHECK(cormp_adapter_decode_status(g_buf, n, &g_stat) == CORMP_OK, "STATUS does not decode");
    FUZZ_CHECK(g_stat.received[ch] == (int64_t)g_ad.ch[ch].received, "STATUS received[%d]", ch);
    FUZZ_CHECK(g_stat.rejected[ch] == (int64_t)cormp_adapter_rejected(&g_ad, ch, -1), "STATUS rejected[%d]", ch);
    return 0;
}
