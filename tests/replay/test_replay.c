/*
 * cormp-replay tests: the event log reader on valid and damaged logs, the
 * event accounting of a replay, byte-identical replays, the recorded driver's
 * lane change detection, the baselines on textbook situations and the
 * agreement arithmetic.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "baselines.h"
#include "compare.h"
#include "cormp_command_msg_t.h"
#include "cormp_ego_msg_t.h"
#include "cormp_maneuver_msg_t.h"
#include "cormp_objects_msg_t.h"
#include "cormp_road_msg_t.h"
#include "driver.h"
#include "eventlog.h"
#include "replay.h"
#include "synth.h"

/* Doubles compared in double (cmocka 1.1's assert_float_equal is float). */
#define assert_near(a, b, eps) assert_true(fabs((double)(a) - (double)(b)) <= (eps))

static cormp_eventlog_reader_t g_rd;
static cormp_eventlog_writer_t g_wr;
static cormp_replay_t g_rep;
static cormp_objects_msg_t g_objs;
static cormp_road_msg_t g_road;
static uint8_t g_buf[65536];
static char g_dir[512];

static long file_bytes(const char *path, uint8_t **data);

static const char *tmpdir(void)
{
    const char *t = getenv("TMPDIR");
    return t != NULL && t[0] != '\0' ? t : "/tmp";
}

static int setup_dir(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "%s/cormp-test-replay-XXXXXX", tmpdir());
    return mkdtemp(g_dir) != NULL ? 0 : -1;
}

static void path_in(char *dst, size_t n, const char *name)
{
    snprintf(dst, n, "%s/%s", g_dir, name);
}

/* ---- message fixtures (generated encoders) ---- */

static int enc_ego(int64_t utime, int64_t seq, double speed, uint8_t *buf)
{
    cormp_ego_msg_t m;
    memset(&m, 0, sizeof m);
    m.utime = utime;
    m.seq = seq;
    m.speed_mps = speed;
    m.length_m = 4.6;
    m.width_m = 1.9;
    return cormp_ego_msg_t_encode(buf, 0, 65536, &m);
}

static int enc_objects(int64_t utime, int64_t seq, uint8_t *buf)
{
    memset(&g_objs, 0, sizeof g_objs);
    g_objs.utime = utime;
    g_objs.seq = seq;
    g_objs.n_obj = 0;
    return cormp_objects_msg_t_encode(buf, 0, 65536, &g_objs);
}

static int enc_road(int64_t utime, int64_t seq, uint8_t *buf)
{
    memset(&g_road, 0, sizeof g_road);
    g_road.utime = utime;
    g_road.seq = seq;
    g_road.n_lane = 2;
    for (int j = 0; j < 2; j++) {
        cormp_lane_msg_t *l = &g_road.lane[j];
        l->id = 100 + j;
        l->rel_index = (int8_t)j;
        l->c[0] = 3.5 * j;
        l->x_start_m = -50.0;
        l->x_end_m = 500.0;
        l->width_m = 3.5;
        l->mark_left = (int8_t)(j == 1 ? 4 : 1);
        l->mark_right = (int8_t)(j == 0 ? 4 : 1);
        l->speed_limit_mps = 30.0;
    }
    return cormp_road_msg_t_encode(buf, 0, 65536, &g_road);
}

static void write_ego(int64_t utime, int64_t seq)
{
    int n = enc_ego(utime, seq, 20.0, g_buf);
    assert_true(n > 0);
    assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_EGO", utime, g_buf, n), CORMP_OK);
}

/* Read a whole log, return the records read. */
static uint64_t read_all(const char *path)
{
    cormp_event_t ev;
    uint64_t n = 0;
    assert_int_equal(cormp_eventlog_open(&g_rd, path), CORMP_OK);
    int r;
    while ((r = cormp_eventlog_next(&g_rd, &ev)) == 1) {
        n++;
    }
    assert_int_equal(r, 0);
    cormp_eventlog_close(&g_rd);
    return n;
}

/* ---- reader ---- */

static void test_reader_valid_log(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "valid.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    for (int i = 0; i < 3; i++) {
        write_ego(1000000 + i * 100000, i + 1);
    }
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);

    cormp_event_t ev;
    assert_int_equal(cormp_eventlog_open(&g_rd, p), CORMP_OK);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(cormp_eventlog_next(&g_rd, &ev), 1);
        assert_string_equal(ev.channel, "CORMP_EGO");
        assert_int_equal(ev.eventnum, i);
        assert_int_equal(ev.utime, 1000000 + i * 100000);
        int n = enc_ego(ev.utime, i + 1, 20.0, g_buf);
        assert_int_equal(ev.data_len, n);
        assert_memory_equal(ev.data, g_buf, (size_t)n);
    }
    assert_int_equal(cormp_eventlog_next(&g_rd, &ev), 0);
    assert_int_equal(g_rd.st.records, 3);
    assert_int_equal(g_rd.st.truncated, 0);
    assert_int_equal(g_rd.st.garbage_bytes, 0);
    assert_int_equal(g_rd.st.backwards_utime, 0);
    cormp_eventlog_close(&g_rd);
}

static void test_reader_truncated_log(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "trunc.lcmlog");
    /* Two records, then a third cut in its data. */
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    write_ego(1000000, 1);
    write_ego(1100000, 2);
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);
    char p3[600];
    path_in(p3, sizeof p3, "one.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p3), CORMP_OK);
    write_ego(1200000, 3);
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);
    FILE *f = fopen(p3, "rb");
    assert_non_null(f);
    size_t len = fread(g_buf, 1, sizeof g_buf, f);
    fclose(f);
    f = fopen(p, "ab");
    assert_non_null(f);
    assert_int_equal(fwrite(g_buf, 1, len - 7, f), len - 7);
    fclose(f);
    assert_int_equal(read_all(p), 2);
    assert_int_equal(g_rd.st.truncated, 1);
    assert_int_equal(g_rd.st.garbage_bytes, 0);

    /* Cut inside the header: sync word and 6 more bytes. */
    f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(g_buf, 1, len, f), len);
    assert_int_equal(fwrite(g_buf, 1, 10, f), 10);
    fclose(f);
    assert_int_equal(read_all(p), 1);
    assert_int_equal(g_rd.st.truncated, 1);
}

static void test_reader_garbage_between_records(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "garbage.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    write_ego(1000000, 1);
    uint8_t junk[37];
    for (int i = 0; i < 37; i++) {
        junk[i] = (uint8_t)(0x11 * (i % 7));
    }
    assert_int_equal(cormp_eventlog_write_raw(&g_wr, junk, sizeof junk), CORMP_OK);
    write_ego(1100000, 2);
    /* A sync word followed by impossible lengths: garbage too (28 bytes). */
    uint8_t fake[28] = {0xED, 0xA1, 0xDA, 0x01};
    memset(fake + 20, 0xff, 8);
    assert_int_equal(cormp_eventlog_write_raw(&g_wr, fake, sizeof fake), CORMP_OK);
    write_ego(1200000, 3);
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);
    assert_int_equal(read_all(p), 3);
    assert_int_equal(g_rd.st.garbage_bytes, 37 + 28);
    assert_int_equal(g_rd.st.resyncs, 2);
    assert_int_equal(g_rd.st.truncated, 0);
}

static void test_reader_corrupt_length_does_not_swallow_records(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "badlen.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    for (int i = 0; i < 5; i++) {
        write_ego(1000000 + i * 100000, i + 1);
    }
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);
    /* Set the data length of the second record to 100000 (inside the sane range). */
    uint8_t *d = NULL;
    FILE *f = fopen(p, "rb");
    assert_non_null(f);
    size_t len = fread(g_buf, 1, sizeof g_buf, f);
    fclose(f);
    size_t rec = len / 5;
    d = g_buf + rec;
    assert_int_equal(d[0], 0xED);
    d[24] = 0x00;
    d[25] = 0x01;
    d[26] = 0x86;
    d[27] = 0xA0;
    f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(g_buf, 1, len, f), len);
    fclose(f);
    assert_int_equal(read_all(p), 4);
    assert_int_equal(g_rd.st.garbage_bytes, rec);
    assert_int_equal(g_rd.st.truncated, 0);
    assert_int_equal(g_rd.st.resyncs, 1);
}

/* ---- replay accounting ---- */

static void run_replay(const char *log, const char *out_dir)
{
    cormp_replay_opts_t o;
    cormp_replay_opts_default(&o);
    o.log_path = log;
    o.out_dir = out_dir;
    const char *err = NULL;
    assert_int_equal(cormp_replay_run(&g_rep, &o, &err), CORMP_OK);
}

static void test_replay_accounts_for_every_event(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "mixed.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    int64_t t0 = 5000000;
    int n;
    for (int k = 0; k < 20; k++) {
        int64_t t = t0 + k * 100000;
        write_ego(t, k + 1);
        n = enc_objects(t, k + 1, g_buf);
        assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_OBJECTS", t, g_buf, n), CORMP_OK);
        n = enc_road(t, k + 1, g_buf);
        assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_ROAD", t, g_buf, n), CORMP_OK);
        if (k == 5 || k == 9) {
            /* Unknown channel: other_channels. */
            assert_int_equal(cormp_eventlog_write(&g_wr, "SOMEONE_ELSE", t, g_buf, 16), CORMP_OK);
        }
        if (k == 7) {
            /* A road message on the ego channel: wrong fingerprint. */
            assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_EGO", t + 10, g_buf, n), CORMP_OK);
        }
        if (k == 12) {
            /* An ego message from the past: the utime goes backwards. */
            int m = enc_ego(t - 350000, 100, 20.0, g_buf);
            assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_EGO", t - 350000, g_buf, m), CORMP_OK);
        }
    }
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);

    char out[600];
    path_in(out, sizeof out, "mixed-out");
    run_replay(p, out);
    const cormp_replay_events_t *e = &g_rep.res.ev;
    assert_int_equal(e->read, 60 + 2 + 1 + 1);
    assert_int_equal(e->other_channels, 2);
    assert_int_equal(e->rejected, 2);
    assert_int_equal(e->rejected_by[CORMP_CH_EGO][CORMP_RX_FINGERPRINT], 1);
    assert_int_equal(e->rejected_by[CORMP_CH_EGO][CORMP_RX_UTIME], 1);
    assert_int_equal(e->used, 60);
    assert_int_equal(e->read, e->used + e->rejected + e->other_channels);
    assert_int_equal(e->log.backwards_utime, 1);
    assert_int_equal(g_rep.res.cycles, 20);
    assert_int_equal(g_rep.res.fallback_cycles, 0);

    /* The output log holds every input (the same channels and utimes) plus
     * one MANEUVER per cycle and a STATUS per second. */
    cormp_event_t ev;
    char olog[700];
    snprintf(olog, sizeof olog, "%s/out.lcmlog", out);
    assert_int_equal(cormp_eventlog_open(&g_rd, olog), CORMP_OK);
    uint64_t inputs = 0, man = 0, status = 0;
    while (cormp_eventlog_next(&g_rd, &ev) == 1) {
        if (strcmp(ev.channel, "CORMP_MANEUVER") == 0) {
            assert_int_equal(ev.utime, t0 + (int64_t)man * 100000);
            static cormp_maneuver_msg_t mm;
            assert_true(cormp_maneuver_msg_t_decode(ev.data, 0, ev.data_len, &mm) == ev.data_len);
            assert_int_equal(mm.utime, ev.utime);
            assert_int_equal(mm.compute_us, 0); /* deterministic replay: no wall clock */
            assert_int_equal(mm.fallback, 0);
            man++;
        } else if (strcmp(ev.channel, "CORMP_STATUS") == 0) {
            status++;
        } else {
            inputs++;
        }
    }
    cormp_eventlog_close(&g_rd);
    assert_int_equal(inputs, e->read);
    assert_int_equal(man, 20);
    assert_int_equal(status, 2);
}

static void test_replay_empty_and_garbage_log(void **state)
{
    (void)state;
    char p[600], out[600];
    path_in(p, sizeof p, "junk.lcmlog");
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    for (int i = 0; i < 1000; i++) {
        fputc((i * 37) & 0xff, f);
    }
    fclose(f);
    path_in(out, sizeof out, "junk-out");
    run_replay(p, out);
    assert_int_equal(g_rep.res.ev.read, 0);
    assert_int_equal(g_rep.res.cycles, 0);
    assert_int_equal(g_rep.res.ev.log.garbage_bytes, 1000);
}

static void write_scene(int64_t t, int64_t seq)
{
    write_ego(t, seq);
    int n = enc_objects(t, seq, g_buf);
    assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_OBJECTS", t, g_buf, n), CORMP_OK);
    n = enc_road(t, seq, g_buf);
    assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_ROAD", t, g_buf, n), CORMP_OK);
}

static void test_replay_skips_long_gaps_and_falls_back_on_stale_input(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "gap.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    /* 1 s of drive, 3 s of silence, 1 s of drive, two hours of silence, 1 s of drive. */
    const int64_t start[3] = {1000000, 1000000 + 3900000, 1000000 + 3900000 + 7200LL * 1000000};
    for (int part = 0; part < 3; part++) {
        for (int k = 0; k < 10; k++) {
            write_scene(start[part] + k * 100000, part * 10 + k + 1);
        }
    }
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);
    run_replay(p, NULL);
    assert_int_equal(g_rep.res.ev.used, 90);
    /* The 3 s gap is planned cycle by cycle: 29 cycles without new input, of
     * which those with the ego, objects and road older than their 300 ms
     * limit (from 1.3 s to 3.8 s: 26 cycles) are stale-input fallbacks. */
    assert_int_equal(g_rep.res.fallback_cycles, 26);
    /* The two-hour gap is longer than max_gap_s (60 s): its cycles are skipped. */
    assert_int_equal(g_rep.res.cycles, 10 + 29 + 10 + 10);
    assert_int_equal(g_rep.res.cycles + g_rep.res.skipped_cycles, (start[2] - start[0]) / 100000 + 10);
    assert_int_equal(g_rep.res.valid_cycles + g_rep.res.fallback_cycles, g_rep.res.cycles);
}

static void test_replay_applies_profile_command(void **state)
{
    (void)state;
    char p[600];
    path_in(p, sizeof p, "cmd.lcmlog");
    assert_int_equal(cormp_eventlog_create(&g_wr, p), CORMP_OK);
    for (int k = 0; k < 10; k++) {
        int64_t t = 1000000 + k * 100000;
        write_scene(t, k + 1);
        if (k == 4) {
            cormp_command_msg_t c;
            memset(&c, 0, sizeof c);
            c.utime = t;
            c.seq = 1;
            c.engage = -1;
            c.profile = CORMP_PROFILE_AGGRESSIVE;
            int n = cormp_command_msg_t_encode(g_buf, 0, (int)sizeof g_buf, &c);
            assert_true(n > 0);
            assert_int_equal(cormp_eventlog_write(&g_wr, "CORMP_COMMAND", t, g_buf, n), CORMP_OK);
        }
    }
    assert_int_equal(cormp_eventlog_finish(&g_wr), CORMP_OK);
    run_replay(p, NULL);
    assert_int_equal(g_rep.res.ev.used, 31);
    assert_int_equal(g_rep.ctx.params.profile, CORMP_PROFILE_AGGRESSIVE);
    assert_int_equal(g_rep.out.profile, CORMP_PROFILE_AGGRESSIVE);
}

/* Damaged copies of a drive (bytes overwritten, cut, inserted, fake sync
 * words): the replay never fails and accounts for every event it read. */
static void test_hostile_logs_are_accounted_for(void **state)
{
    (void)state;
    char p[600], q[600];
    path_in(p, sizeof p, "clean.lcmlog");
    path_in(q, sizeof q, "hostile.lcmlog");
    cormp_synth_t s;
    cormp_synth_default(&s);
    s.duration_s = 5.0;
    s.n_objects = 4;
    assert_int_equal(cormp_synth_write(&s, p, NULL), CORMP_OK);
    uint8_t *clean = NULL;
    long n = file_bytes(p, &clean);
    assert_true(n > 1000);
    static uint8_t mut[1 << 20];
    assert_true((size_t)n + 4096 < sizeof mut);
    uint32_t rng = 12345;
    uint64_t garbage = 0, truncated = 0, rejected = 0, resyncs = 0;
    for (int variant = 0; variant < 40; variant++) {
        memcpy(mut, clean, (size_t)n);
        size_t len = (size_t)n;
        int hits = 1 + variant % 17;
        for (int h = 0; h < hits && len > 64; h++) {
            rng = rng * 1664525u + 1013904223u;
            size_t at = (rng >> 8) % (len - 8);
            switch (variant % 4) {
            case 0: mut[at] = (uint8_t)(rng >> 3); break;                 /* a byte overwritten */
            case 1: len = at + 8; break;                                   /* cut */
            case 2:                                                        /* 3 bytes inserted */
                memmove(mut + at + 3, mut + at, len - at);
                mut[at] = 0xA5;
                mut[at + 1] = 0x5A;
                mut[at + 2] = (uint8_t)rng;
                len += 3;
                break;
            default:                                                       /* a fake sync word */
                mut[at] = 0xED;
                mut[at + 1] = 0xA1;
                mut[at + 2] = 0xDA;
                mut[at + 3] = 0x01;
                break;
            }
        }
        FILE *f = fopen(q, "wb");
        assert_non_null(f);
        assert_int_equal(fwrite(mut, 1, len, f), len);
        fclose(f);
        run_replay(q, NULL);
        const cormp_replay_events_t *e = &g_rep.res.ev;
        assert_int_equal(e->read, e->used + e->rejected + e->other_channels);
        uint64_t by = 0;
        for (int c = 0; c < CORMP_N_CHANNELS; c++) {
            for (int r = 0; r < CORMP_N_RX_REASONS; r++) {
                by += e->rejected_by[c][r];
            }
        }
        assert_int_equal(by, e->rejected);
        assert_true(e->read <= 153);
        garbage += e->log.garbage_bytes;
        truncated += e->log.truncated;
        rejected += e->rejected;
        resyncs += e->log.resyncs;
    }
    /* The damage was seen: the test exercised the reader's and adapter's paths. */
    assert_true(garbage > 0);
    assert_true(truncated > 0);
    assert_true(rejected > 0);
    assert_true(resyncs > 0);
    free(clean);
}

/* ---- determinism ---- */

static long file_bytes(const char *path, uint8_t **data)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return -1;
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    *data = malloc((size_t)n + 1);
    if (*data == NULL || fread(*data, 1, (size_t)n, f) != (size_t)n) {
        fclose(f);
        return -1;
    }
    fclose(f);
    return n;
}

static void test_replay_twice_gives_identical_bytes(void **state)
{
    (void)state;
    char p[600], a[600], b[600];
    path_in(p, sizeof p, "drive.lcmlog");
    cormp_synth_t s;
    cormp_synth_default(&s);
    s.duration_s = 30.0;
    s.n_objects = 8;
    s.n_lc = 1;
    s.lc_start_s[0] = 8.05;
    s.lc_dir[0] = 1;
    assert_int_equal(cormp_synth_write(&s, p, NULL), CORMP_OK);
    path_in(a, sizeof a, "run-a");
    path_in(b, sizeof b, "run-b");
    run_replay(p, a);
    assert_int_equal(g_rep.res.cycles, 301);
    run_replay(p, b);
    const char *names[5] = {"out.lcmlog", "cycles.jsonl", "cycles.csv", "summary.json", "summary.txt"};
    for (int i = 0; i < 5; i++) {
        char fa[700], fb[700];
        snprintf(fa, sizeof fa, "%s/%s", a, names[i]);
        snprintf(fb, sizeof fb, "%s/%s", b, names[i]);
        uint8_t *da = NULL, *db = NULL;
        long na = file_bytes(fa, &da), nb = file_bytes(fb, &db);
        assert_true(na > 0);
        assert_int_equal(na, nb);
        assert_memory_equal(da, db, (size_t)na);
        free(da);
        free(db);
    }
}

/* ---- driver detection ---- */

static void test_scripted_lane_change_left_is_one_cll(void **state)
{
    (void)state;
    char p[600], out[600];
    path_in(p, sizeof p, "cll.lcmlog");
    cormp_synth_t s;
    cormp_synth_default(&s);
    s.duration_s = 20.0;
    s.n_lc = 1;
    s.lc_start_s[0] = 8.05; /* half-cosine over 4 s: the ego's centre crosses at 10.05 s */
    s.lc_dir[0] = 1;
    assert_int_equal(cormp_synth_write(&s, p, NULL), CORMP_OK);
    path_in(out, sizeof out, "cll-out");
    run_replay(p, out);
    assert_int_equal(g_rep.res.driver_changes[0], 1);
    assert_int_equal(g_rep.res.driver_changes[1], 0);

    /* Exactly one cycle carries the driver's CLL: the first one in the new lane, at 10.1 s. */
    char jl[700];
    snprintf(jl, sizeof jl, "%s/cycles.jsonl", out);
    FILE *f = fopen(jl, "r");
    assert_non_null(f);
    static char line[16384];
    int n_cll = 0;
    double t_cll = -1.0;
    while (fgets(line, sizeof line, f) != NULL) {
        if (strstr(line, "\"driver_lat\": \"CLL\"") != NULL) {
            n_cll++;
            assert_int_equal(sscanf(line, "{\"t_s\": %lf", &t_cll), 1);
        }
        assert_null(strstr(line, "\"driver_lat\": \"CLR\""));
    }
    fclose(f);
    assert_int_equal(n_cll, 1);
    assert_near(t_cll, 10.1, 1e-9);
}

static void set_lanes(cormp_world_t *w, int ego_lane)
{
    w->n_lane = 3;
    for (int j = 0; j < 3; j++) {
        w->lane[j].id = 100 + j;
        w->lane[j].rel_index = (int8_t)(j - ego_lane);
    }
}

static void test_driver_wobble_on_the_line_is_no_lane_change(void **state)
{
    (void)state;
    static cormp_world_t w;
    cormp_world_clear(&w);
    cormp_driver_params_t p;
    cormp_driver_params_default(&p);
    cormp_driver_t d;
    cormp_driver_init(&d, &p);
    cormp_driver_change_t c;
    int confirmed = 0;
    /* 2 s in lane 100, 0.5 s in lane 101, back to 100 for 2 s: no change. */
    for (int k = 0; k < 45; k++) {
        set_lanes(&w, (k >= 20 && k < 25) ? 1 : 0);
        confirmed += cormp_driver_step(&d, &w, (uint64_t)k, k * 100000, &c);
    }
    assert_int_equal(confirmed, 0);
    assert_int_equal(d.cancelled, 1);
    /* Then a real change left (to 101 for 1.5 s) and back right (to 100). */
    for (int k = 45; k < 80; k++) {
        set_lanes(&w, k < 60 ? 1 : 0);
        if (cormp_driver_step(&d, &w, (uint64_t)k, k * 100000, &c)) {
            confirmed++;
            /* Confirmed once the new lane was kept 10 cycles (1 s at 10 Hz), the crossing one included,
             * and dated at the crossing. */
            if (c.dir == CORMP_LAT_CLR) {
                assert_int_equal(c.cycle, 60);
                assert_int_equal(k, 69);
            } else {
                assert_int_equal(c.cycle, 45);
                assert_int_equal(k, 54);
            }
        }
    }
    assert_int_equal(confirmed, 2);
    assert_int_equal(d.changes[CORMP_LAT_CLL], 1);
    assert_int_equal(d.changes[CORMP_LAT_CLR], 1);
    assert_int_equal(cormp_driver_lon(&p, 0.2, 0.0), CORMP_LON_STOP);
    assert_int_equal(cormp_driver_lon(&p, 10.0, 0.5), CORMP_LON_ACC);
    assert_int_equal(cormp_driver_lon(&p, 10.0, -0.5), CORMP_LON_DEC);
    assert_int_equal(cormp_driver_lon(&p, 10.0, 0.1), CORMP_LON_HOLD);
}

/* ---- baselines ---- */

/* Two lanes, ego in the right one at 25 m/s, limit 30 m/s; out says every
 * keep-lane maneuver and CLL are feasible (there is no right lane). */
static void textbook(cormp_world_t *w, cormp_output_t *out, int slow_lead)
{
    cormp_world_clear(w);
    w->ego.speed_mps = 25.0;
    w->ego.length_m = 4.6;
    w->ego.width_m = 1.9;
    w->n_lane = 2;
    for (int j = 0; j < 2; j++) {
        cormp_lane_t *l = &w->lane[j];
        memset(l, 0, sizeof *l);
        l->id = 100 + j;
        l->rel_index = (int8_t)j;
        l->c[0] = 3.5 * j;
        l->x_start_m = -50.0;
        l->x_end_m = 500.0;
        l->width_m = 3.5;
        l->speed_limit_mps = 30.0;
    }
    if (slow_lead) {
        cormp_object_t *o = &w->obj[0];
        memset(o, 0, sizeof *o);
        o->id = 1;
        o->cls = CORMP_CLASS_CAR;
        o->x_m = 35.0;
        o->vx_mps = 15.0;
        o->length_m = 4.5;
        o->width_m = 1.8;
        o->exist_prob = 1.0;
        w->n_obj = 1;
    }
    memset(out, 0, sizeof *out);
    const double acc[CORMP_N_MANEUVERS] = {0.0, 0.0, 1.0, 0.0, -1.5, -2.0};
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        cormp_eval_t *e = &out->eval[m];
        e->feasible = m != CORMP_M_CLR;
        e->reject = e->feasible ? CORMP_REJ_NONE : CORMP_REJ_NO_LANE;
        e->accel_mps2 = acc[m];
        e->target_speed_mps = 25.0 + 4.0 * acc[m] > 0.0 ? 25.0 + 4.0 * acc[m] : 0.0;
        e->target_lane_rel = (int8_t)(m == CORMP_M_CLL ? 1 : 0);
        e->ttc_min_s = 1e3;
        e->min_gap_m = 1e3;
        e->end_s_m = 100.0 + 8.0 * acc[m];
        for (int k = 0; k < 4; k++) {
            e->ctrl_x_m[k] = e->end_s_m * k / 3.0;
            e->ctrl_y_m[k] = k >= 2 ? 3.5 * e->target_lane_rel : 0.0;
        }
    }
    out->maneuver = CORMP_M_KLS;
    out->target_speed_mps = 25.0;
}

static void test_mobil_slow_lead_free_left_lane_changes_left(void **state)
{
    (void)state;
    static cormp_world_t w;
    static cormp_output_t out;
    cormp_baseline_params_t bp;
    cormp_baseline_params_default(&bp);
    cormp_params_t cp;
    cormp_params_default(&cp);
    cormp_baseline_decision_t d[CORMP_N_BASELINES];

    textbook(&w, &out, 1);
    cormp_baselines_run(&bp, &cp, &w, &out, 1, d);
    assert_int_equal(d[CORMP_BL_MOBIL].lat, CORMP_LAT_CLL);
    assert_true(d[CORMP_BL_MOBIL].score > bp.mobil_a_th_mps2);
    /* IDM free road in the left lane at 25 of 30 m/s: 1 - (25/30)^4. */
    assert_near(d[CORMP_BL_MOBIL].accel_mps2, 1.0 - 0.482253, 1e-5);

    /* The same but identification found the change left infeasible: no change. */
    out.eval[CORMP_M_CLL].feasible = 0;
    out.eval[CORMP_M_CLL].reject = CORMP_REJ_TTC;
    cormp_baselines_run(&bp, &cp, &w, &out, 1, d);
    assert_int_equal(d[CORMP_BL_MOBIL].lat, CORMP_LAT_NLC);
    assert_int_not_equal(d[CORMP_BL_SM1].lat, CORMP_LAT_CLL);
    assert_int_not_equal(d[CORMP_BL_UTILITY].lat, CORMP_LAT_CLL);
}

static void test_mobil_free_road_keeps_lane(void **state)
{
    (void)state;
    static cormp_world_t w;
    static cormp_output_t out;
    cormp_baseline_params_t bp;
    cormp_baseline_params_default(&bp);
    cormp_params_t cp;
    cormp_params_default(&cp);
    cormp_baseline_decision_t d[CORMP_N_BASELINES];
    textbook(&w, &out, 0);
    cormp_baselines_run(&bp, &cp, &w, &out, 1, d);
    assert_int_equal(d[CORMP_BL_MOBIL].lat, CORMP_LAT_NLC);
    assert_near(d[CORMP_BL_MOBIL].score, 0.0, 1e-12);
    /* On a free road the lane change only costs: SM1 and utility keep the lane too. */
    assert_int_equal(d[CORMP_BL_SM1].lat, CORMP_LAT_NLC);
    assert_int_equal(d[CORMP_BL_UTILITY].lat, CORMP_LAT_NLC);
}

static void test_cost_planners_choose_only_feasible(void **state)
{
    (void)state;
    static cormp_world_t w;
    static cormp_output_t out;
    cormp_baseline_params_t bp;
    cormp_baseline_params_default(&bp);
    cormp_params_t cp;
    cormp_params_default(&cp);
    cormp_baseline_decision_t d[CORMP_N_BASELINES];
    textbook(&w, &out, 1);
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        out.eval[m].feasible = m == CORMP_M_KLD;
    }
    cormp_baselines_run(&bp, &cp, &w, &out, 1, d);
    assert_int_equal(d[CORMP_BL_SM1].maneuver, CORMP_M_KLD);
    assert_int_equal(d[CORMP_BL_UTILITY].maneuver, CORMP_M_KLD);
    assert_near(d[CORMP_BL_SM1].target_speed_mps, 19.0, 1e-12);
    assert_near(d[CORMP_BL_UTILITY].accel_mps2, -1.5, 1e-12);
    /* Nothing feasible: NLC with the planner's fallback speed. */
    out.eval[CORMP_M_KLD].feasible = 0;
    out.target_speed_mps = 7.0;
    cormp_baselines_run(&bp, &cp, &w, &out, 1, d);
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        assert_int_equal(d[b].lat, CORMP_LAT_NLC);
    }
    assert_near(d[CORMP_BL_SM1].target_speed_mps, 7.0, 1e-12);
}

/* ---- agreement arithmetic ---- */

static cormp_compare_t g_cmp;

/* A scripted proposal: planner proposes dir from from_ds to to_ds (deciseconds). */
typedef struct {
    int planner;
    uint8_t dir;
    int64_t from_ds, to_ds;
} script_t;

/* Feed the planners' proposals cycle by cycle (0.1 s), in time order. */
static void play(const script_t *sc, int n, int64_t end_ds)
{
    for (int64_t t = 0; t <= end_ds; t++) {
        uint8_t lat[CORMP_N_PLANNERS] = {0, 0, 0, 0};
        for (int i = 0; i < n; i++) {
            if (t >= sc[i].from_ds && t <= sc[i].to_ds) {
                lat[sc[i].planner] = sc[i].dir;
            }
        }
        cormp_compare_proposals(&g_cmp, t * 100000, lat);
    }
}

static void test_agreement_arithmetic(void **state)
{
    (void)state;
    cormp_compare_init(&g_cmp, 5.0, 1.0);
    /* cormp: CLL at 96.0-98.0 s (4 s ahead of the driver's 100 s change),
     * CLL at 150 s (never made), CLR at 299.5-301 s (0.5 s ahead of 300 s).
     * MOBIL: CLL from 90 s to 97 s (lead capped at the 5 s window) and
     * CLL at 200.5 s (0.5 s after the driver's 200 s change: lead -0.5 s). */
    const script_t sc[] = {{CORMP_PL_MOBIL, CORMP_LAT_CLL, 900, 970},
                           {CORMP_PL_CORMP, CORMP_LAT_CLL, 960, 980},
                           {CORMP_PL_CORMP, CORMP_LAT_CLL, 1500, 1510},
                           {CORMP_PL_MOBIL, CORMP_LAT_CLL, 2005, 2010},
                           {CORMP_PL_CORMP, CORMP_LAT_CLR, 2995, 3010}};
    play(sc, (int)(sizeof sc / sizeof sc[0]), 3200);
    cormp_compare_driver_change(&g_cmp, CORMP_LAT_CLL, 100000000);
    cormp_compare_driver_change(&g_cmp, CORMP_LAT_CLL, 200000000);
    cormp_compare_driver_change(&g_cmp, CORMP_LAT_CLR, 300000000);
    const double sp[CORMP_N_EFF] = {20.0, 22.0, 24.0, 26.0, 28.0};
    const double ac[CORMP_N_EFF] = {0.5, -0.5, 1.0, 0.0, 0.25};
    const double sp2[CORMP_N_EFF] = {22.0, 22.0, 22.0, 22.0, 22.0};
    const double ac2[CORMP_N_EFF] = {-0.5, 0.5, 0.0, 0.0, 0.25};
    cormp_compare_efficiency(&g_cmp, sp, ac);
    cormp_compare_efficiency(&g_cmp, sp2, ac2);
    cormp_agree_t a[CORMP_N_PLANNERS];
    cormp_compare_finish(&g_cmp, a);

    const cormp_agree_t *c = &a[CORMP_PL_CORMP];
    assert_int_equal(c->dir[0].driver, 2);
    assert_int_equal(c->dir[0].matched, 1);
    assert_near(c->dir[0].share, 0.5, 1e-12);
    assert_near(c->dir[0].mean_lead_s, 4.0, 1e-9);
    assert_int_equal(c->dir[1].driver, 1);
    assert_int_equal(c->dir[1].matched, 1);
    assert_near(c->dir[1].mean_lead_s, 0.5, 1e-9);
    assert_int_equal(c->proposed_not_made[0], 1);
    assert_int_equal(c->proposed_not_made[1], 0);

    const cormp_agree_t *m = &a[CORMP_PL_MOBIL];
    assert_int_equal(m->dir[0].matched, 2);
    assert_near(m->dir[0].share, 1.0, 1e-12);
    assert_near(m->dir[0].mean_lead_s, (5.0 - 0.5) / 2.0, 1e-9);
    assert_int_equal(m->dir[1].matched, 0);
    assert_int_equal(m->proposed_not_made[0], 0);

    const cormp_agree_t *s = &a[CORMP_PL_SM1];
    assert_int_equal(s->dir[0].matched, 0);
    assert_near(s->dir[0].share, 0.0, 1e-12);
    assert_int_equal(s->proposed_not_made[0] + s->proposed_not_made[1], 0);

    assert_near(cormp_compare_avg_speed(&g_cmp, CORMP_EFF_DRIVER), 21.0, 1e-12);
    assert_near(cormp_compare_avg_accel(&g_cmp, CORMP_EFF_DRIVER), 0.0, 1e-12);
    assert_near(cormp_compare_avg_speed(&g_cmp, 1 + CORMP_PL_UTILITY), 25.0, 1e-12);
    assert_near(cormp_compare_avg_accel(&g_cmp, 1 + CORMP_PL_MOBIL), 0.5, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reader_valid_log),
        cmocka_unit_test(test_reader_truncated_log),
        cmocka_unit_test(test_reader_garbage_between_records),
        cmocka_unit_test(test_reader_corrupt_length_does_not_swallow_records),
        cmocka_unit_test(test_replay_accounts_for_every_event),
        cmocka_unit_test(test_replay_empty_and_garbage_log),
        cmocka_unit_test(test_replay_skips_long_gaps_and_falls_back_on_stale_input),
        cmocka_unit_test(test_replay_applies_profile_command),
        cmocka_unit_test(test_hostile_logs_are_accounted_for),
        cmocka_unit_test(test_replay_twice_gives_identical_bytes),
        cmocka_unit_test(test_scripted_lane_change_left_is_one_cll),
        cmocka_unit_test(test_driver_wobble_on_the_line_is_no_lane_change),
        cmocka_unit_test(test_mobil_slow_lead_free_left_lane_changes_left),
        cmocka_unit_test(test_mobil_free_road_keeps_lane),
        cmocka_unit_test(test_cost_planners_choose_only_feasible),
        cmocka_unit_test(test_agreement_arithmetic),
    };
    return cmocka_run_group_tests(tests, setup_dir, NULL);
}
