/*
 * cormp-replay: the simulated clock and the pipeline (see replay.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "replay.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "output.h"

#define UTIME_MAX_SANE ((int64_t)1 << 62)
#define PATH_MAX_LEN 4096

void cormp_replay_opts_default(cormp_replay_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->rate_hz = 10.0;
    o->speed = 0.0;
    o->lcm_url = "udpm://239.255.76.67:7667?ttl=0";
    o->window_s = 5.0;
    o->after_s = 1.0;
    o->max_gap_s = 60.0;
    cormp_params_default(&o->params);
    cormp_adapter_config_default(&o->adcfg);
    cormp_driver_params_default(&o->dp);
    cormp_baseline_params_default(&o->bp);
}

static int64_t wall_ns(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + (int64_t)ts.tv_nsec;
}

/* --speed: sleep until the wall clock reaches utime's place on the replay. */
static void pace_to(cormp_replay_t *r, int64_t utime)
{
    if (r->o.speed <= 0.0 || utime < r->res.first_us) {
        return;
    }
    double rel_ns = (double)(utime - r->res.first_us) * 1e3 / r->o.speed;
    int64_t target = r->wall0_ns + (int64_t)rel_ns;
    struct timespec ts;
    ts.tv_sec = (time_t)(target / 1000000000);
    ts.tv_nsec = (long)(target % 1000000000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
    }
}

static void publish(cormp_replay_t *r, const char *channel, const void *data, int len)
{
    if (r->lcm != NULL) {
        (void)lcm_publish((lcm_t *)r->lcm, channel, data, (unsigned)len);
    }
}

static int log_write(cormp_replay_t *r, const char *channel, int64_t utime, const void *data, int32_t len)
{
    if (!r->write_files) {
        return 0;
    }
    return cormp_eventlog_write(&r->wr, channel, utime, data, len) == CORMP_OK ? 0 : -1;
}

static void apply_command(cormp_replay_t *r)
{
    cormp_adapter_command_t cmd;
    if (!cormp_adapter_take_command(&r->ad, &cmd)) {
        return;
    }
    if (cmd.engage >= 0) {
        r->engaged = (uint8_t)cmd.engage;
    }
    if (cmd.profile >= 0) {
        cormp_params_t p = r->ctx.params;
        p.profile = (uint8_t)cmd.profile;
        if (cmd.profile == CORMP_PROFILE_CUSTOM) {
            memcpy(p.rank, cmd.rank, sizeof p.rank);
        }
        /* An invalid profile is refused by the core and the old one kept. */
        if (cormp_set_params(&r->ctx, &p) != CORMP_OK) {
            r->res.commands_refused++;
        }
    }
}

static void handle_event(cormp_replay_t *r, const cormp_event_t *ev, int64_t now_us)
{
    cormp_replay_events_t *e = &r->res.ev;
    e->read++;
    if (ev->utime < 0 || ev->utime > UTIME_MAX_SANE) {
        e->utime_out_of_range++;
    }
    if (strcmp(ev->channel, r->o.adcfg.out_maneuver) == 0 || strcmp(ev->channel, r->o.adcfg.out_status) == 0) {
        /* An earlier run's outputs: not inputs, and not copied (this run writes its own). */
        e->other_channels++;
        e->output_channels++;
        return;
    }
    if (ev->data != NULL) {
        (void)log_write(r, ev->channel, ev->utime, ev->data, ev->data_len);
        pace_to(r, ev->utime);
        publish(r, ev->channel, ev->data, ev->data_len);
    }
    int ch = cormp_adapter_channel_of(&r->ad, ev->channel);
    if (ch < 0) {
        e->other_channels++;
        return;
    }
    if (ev->oversize || ev->data == NULL) {
        e->rejected++;
        e->rejected_by[ch][CORMP_RX_SIZE]++;
        return;
    }
    cormp_status_t st = cormp_adapter_handle(&r->ad, ch, ev->data, ev->data_len, now_us);
    if (st == CORMP_OK) {
        e->used++;
        if (ch == CORMP_CH_COMMAND) {
            apply_command(r);
        }
    } else {
        int reason = r->ad.ch[ch].last_reason;
        if (reason < 0 || reason >= CORMP_N_RX_REASONS) {
            reason = CORMP_RX_DECODE;
        }
        e->rejected++;
        e->rejected_by[ch][reason]++;
    }
}

static void ring_flush_one(cormp_replay_t *r)
{
    const cormp_cycle_rec_t *rec = &r->ring[r->ring_head % CORMP_REPLAY_RING];
    cormp_out_jsonl(r->jsonl, rec);
    cormp_out_csv(r->csv, rec);
    r->ring_head++;
    r->ring_count--;
}

static void fill_record(cormp_replay_t *r, cormp_cycle_rec_t *rec, int64_t now_us, int have_world,
                        const cormp_baseline_decision_t bl[CORMP_N_BASELINES])
{
    const cormp_output_t *out = &r->out;
    rec->t_s = (double)(now_us - r->res.first_us) * 1e-6;
    rec->utime = now_us;
    rec->cycle = r->res.cycles;
    rec->decision = out->maneuver;
    rec->fallback = out->fallback;
    rec->lat_mode = out->lat_mode;
    rec->target_speed_mps = out->target_speed_mps;
    rec->accel_cmd_mps2 = out->accel_cmd_mps2;
    rec->margin = out->margin;
    rec->ego_speed_mps = have_world ? r->world.ego.speed_mps : (double)NAN;
    rec->ego_accel_mps2 = have_world ? r->world.ego.accel_mps2 : (double)NAN;
    rec->ego_lane_id = have_world ? cormp_lane_id_at(&r->world, 0) : -1;
    rec->driver_lat = CORMP_LAT_NLC;
    rec->driver_lon = have_world ? cormp_driver_lon(&r->o.dp, r->world.ego.speed_mps, r->world.ego.accel_mps2)
                                 : CORMP_LON_HOLD;
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        rec->bl_lat[b] = bl[b].lat;
        rec->bl_speed[b] = bl[b].target_speed_mps;
    }
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        const cormp_eval_t *e = &out->eval[m];
        rec->m[m].feasible = e->feasible;
        rec->m[m].reject = e->reject;
        memcpy(rec->m[m].mu, e->mu, sizeof rec->m[m].mu);
        memcpy(rec->m[m].state, e->state, sizeof rec->m[m].state);
        rec->m[m].value = e->value;
    }
}

static uint8_t lat_of_maneuver(uint8_t m)
{
    return m == CORMP_M_CLL ? CORMP_LAT_CLL : (m == CORMP_M_CLR ? CORMP_LAT_CLR : CORMP_LAT_NLC);
}

static int run_cycle(cormp_replay_t *r, int64_t now_us)
{
    uint8_t stale = 0;
    int64_t age[CORMP_N_CHANNELS];
    cormp_status_t bst = cormp_adapter_build_world(&r->ad, now_us, &r->world, &stale, age);
    int valid = 0;
    if (bst == CORMP_OK) {
        cormp_status_t sst = cormp_step(&r->ctx, &r->world, now_us, &r->out);
        valid = sst == CORMP_OK;
    } else {
        cormp_fallback(&r->ctx, now_us, cormp_adapter_fallback_of(bst), &r->out);
    }
    if (r->out.fallback != CORMP_FB_NONE) {
        r->res.fallback_cycles++;
    }
    /* The driver is read from the ego and road whenever both were received. */
    int have_world = r->ad.ch[CORMP_CH_EGO].have && r->ad.ch[CORMP_CH_ROAD].have;

    cormp_baseline_decision_t bl[CORMP_N_BASELINES];
    cormp_baselines_run(&r->o.bp, &r->ctx.params, &r->world, &r->out, valid, bl);

    uint8_t lat[CORMP_N_PLANNERS];
    lat[CORMP_PL_CORMP] = lat_of_maneuver(r->out.maneuver);
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        lat[1 + b] = bl[b].lat;
    }
    cormp_compare_proposals(&r->cmp, now_us, lat);
    if (valid) {
        r->res.valid_cycles++;
        double sp[CORMP_N_EFF], ac[CORMP_N_EFF];
        sp[CORMP_EFF_DRIVER] = r->world.ego.speed_mps;
        ac[CORMP_EFF_DRIVER] = r->world.ego.accel_mps2;
        sp[1 + CORMP_PL_CORMP] = r->out.target_speed_mps;
        ac[1 + CORMP_PL_CORMP] = r->out.accel_cmd_mps2;
        for (int b = 0; b < CORMP_N_BASELINES; b++) {
            sp[2 + b] = bl[b].target_speed_mps;
            ac[2 + b] = bl[b].accel_mps2;
        }
        cormp_compare_efficiency(&r->cmp, sp, ac);
    }

    if (r->write_files) {
        if (r->ring_count >= r->ring_delay) {
            ring_flush_one(r);
        }
        cormp_cycle_rec_t *rec = &r->ring[r->res.cycles % CORMP_REPLAY_RING];
        fill_record(r, rec, now_us, have_world, bl);
        r->ring_count++;
    }
    cormp_driver_change_t chg;
    if (cormp_driver_step(&r->drv, have_world ? &r->world : NULL, r->res.cycles, now_us, &chg)) {
        cormp_compare_driver_change(&r->cmp, chg.dir, chg.utime_us);
        r->res.driver_changes[chg.dir == CORMP_LAT_CLL ? 0 : 1]++;
        /* The crossing cycle is still held back in the ring: mark it there. */
        if (r->write_files && chg.cycle >= r->ring_head) {
            r->ring[chg.cycle % CORMP_REPLAY_RING].driver_lat = chg.dir;
        }
    }

    if (r->write_files || r->lcm != NULL) {
        cormp_maneuver_meta_t meta;
        memset(&meta, 0, sizeof meta);
        meta.now_us = now_us;
        meta.stale_mask = stale;
        memcpy(meta.age_us, age, sizeof meta.age_us);
        meta.engaged = r->engaged;
        meta.compute_us = 0;
        int n = cormp_adapter_encode_maneuver(&r->ad, &r->out, &meta, r->enc.maneuver,
                                              (int)sizeof r->enc.maneuver);
        if (n > 0) {
            pace_to(r, now_us);
            if (log_write(r, r->o.adcfg.out_maneuver, now_us, r->enc.maneuver, n) < 0) {
                return -1;
            }
            publish(r, r->o.adcfg.out_maneuver, r->enc.maneuver, n);
        }
        if (now_us >= r->next_status_us) {
            r->next_status_us = now_us + 1000000;
            cormp_status_info_t info;
            memset(&info, 0, sizeof info);
            info.now_us = now_us;
            info.health = r->out.fallback != CORMP_FB_NONE ? 1 : 0;
            info.engaged = r->engaged;
            info.profile = r->ctx.params.profile;
            info.last_fallback = r->out.fallback;
            info.stale_mask = stale;
            info.cycles = (int64_t)r->res.cycles + 1;
            info.fallbacks = (int64_t)r->res.fallback_cycles;
            n = cormp_adapter_encode_status(&r->ad, &info, r->enc.status, (int)sizeof r->enc.status);
            if (n > 0) {
                if (log_write(r, r->o.adcfg.out_status, now_us, r->enc.status, n) < 0) {
                    return -1;
                }
                publish(r, r->o.adcfg.out_status, r->enc.status, n);
            }
        }
    }
    r->res.last_us = now_us;
    r->res.cycles++;
    return 0;
}

static FILE *open_out(const char *dir, const char *name)
{
    char path[PATH_MAX_LEN];
    int n = snprintf(path, sizeof path, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= sizeof path) {
        return NULL;
    }
    return fopen(path, "w");
}

static cormp_status_t open_outputs(cormp_replay_t *r, const char **err)
{
    const char *dir = r->o.out_dir;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        *err = "cannot create the output folder";
        return CORMP_ERR_IO;
    }
    char path[PATH_MAX_LEN];
    int n = snprintf(path, sizeof path, "%s/out.lcmlog", dir);
    if (n < 0 || (size_t)n >= sizeof path || cormp_eventlog_create(&r->wr, path) != CORMP_OK) {
        *err = "cannot create out.lcmlog";
        return CORMP_ERR_IO;
    }
    r->jsonl = open_out(dir, "cycles.jsonl");
    r->csv = open_out(dir, "cycles.csv");
    if (r->jsonl == NULL || r->csv == NULL) {
        *err = "cannot create cycles.jsonl / cycles.csv";
        return CORMP_ERR_IO;
    }
    cormp_out_csv_header(r->csv);
    return CORMP_OK;
}

static cormp_status_t close_outputs(cormp_replay_t *r, const char **err)
{
    cormp_status_t st = CORMP_OK;
    if (r->jsonl != NULL && fclose(r->jsonl) != 0) {
        st = CORMP_ERR_IO;
    }
    if (r->csv != NULL && fclose(r->csv) != 0) {
        st = CORMP_ERR_IO;
    }
    r->jsonl = NULL;
    r->csv = NULL;
    if (r->wr.fp != NULL && cormp_eventlog_finish(&r->wr) != CORMP_OK) {
        st = CORMP_ERR_IO;
    }
    if (st != CORMP_OK) {
        *err = "writing the outputs failed";
        return st;
    }
    const char *names[2] = {"summary.json", "summary.txt"};
    for (int i = 0; i < 2; i++) {
        FILE *f = open_out(r->o.out_dir, names[i]);
        if (f == NULL) {
            *err = "cannot create the summary";
            return CORMP_ERR_IO;
        }
        if (i == 0) {
            cormp_out_summary_json(f, r);
        } else {
            cormp_out_summary_txt(f, r);
        }
        if (fclose(f) != 0) {
            *err = "writing the summary failed";
            return CORMP_ERR_IO;
        }
    }
    return CORMP_OK;
}

static cormp_status_t check_opts(const cormp_replay_opts_t *o, const char **err)
{
    const char *bad = NULL;
    if (o->log_path == NULL) {
        *err = "no log given";
        return CORMP_ERR_CONFIG;
    }
    if (!(o->rate_hz >= 1.0 && o->rate_hz <= 50.0)) {
        *err = "rate must be in [1, 50] Hz";
        return CORMP_ERR_CONFIG;
    }
    if (!(o->speed >= 0.0 && o->speed <= 1e6)) {
        *err = "speed must be in (0, 1e6]";
        return CORMP_ERR_CONFIG;
    }
    if (!(o->window_s >= 0.0 && o->window_s <= 600.0) || !(o->after_s >= 0.0 && o->after_s <= 600.0)) {
        *err = "window must be in [0, 600] s";
        return CORMP_ERR_CONFIG;
    }
    if (!(o->max_gap_s >= 1.0 && o->max_gap_s <= 86400.0)) {
        *err = "max gap must be in [1, 86400] s";
        return CORMP_ERR_CONFIG;
    }
    if (!(o->dp.hold_s >= 0.0) || o->dp.hold_s * o->rate_hz + 2.0 > (double)CORMP_REPLAY_RING) {
        *err = "driver hold time too long for the cycle buffer at this rate";
        return CORMP_ERR_CONFIG;
    }
    if (cormp_adapter_config_validate(&o->adcfg, &bad) != CORMP_OK) {
        *err = bad != NULL ? bad : "bad channel configuration";
        return CORMP_ERR_CONFIG;
    }
    if (cormp_params_validate(&o->params, &bad) != CORMP_OK) {
        *err = bad != NULL ? bad : "bad planner parameters";
        return CORMP_ERR_CONFIG;
    }
    return CORMP_OK;
}

cormp_status_t cormp_replay_run(cormp_replay_t *r, const cormp_replay_opts_t *o, const char **err)
{
    const char *dummy = NULL;
    if (err == NULL) {
        err = &dummy;
    }
    *err = NULL;
    if (r == NULL || o == NULL) {
        *err = "null argument";
        return CORMP_ERR_NULL;
    }
    cormp_status_t st = check_opts(o, err);
    if (st != CORMP_OK) {
        return st;
    }
    r->o = *o;
    r->o.params.rate_hz = o->rate_hz;
    memset(&r->res, 0, sizeof r->res);
    r->jsonl = NULL;
    r->csv = NULL;
    r->wr.fp = NULL;
    r->lcm = NULL;
    r->engaged = 1;
    r->ring_head = 0;
    r->ring_count = 0;
    r->ring_delay = (uint64_t)ceil(o->dp.hold_s * o->rate_hz) + 2u;
    r->next_status_us = INT64_MIN;
    if (cormp_adapter_init(&r->ad, &r->o.adcfg) != CORMP_OK || cormp_init(&r->ctx, &r->o.params) != CORMP_OK) {
        *err = "planner or adapter parameters refused";
        return CORMP_ERR_CONFIG;
    }
    r->o.dp.rate_hz = o->rate_hz;
    cormp_driver_init(&r->drv, &r->o.dp);
    cormp_compare_init(&r->cmp, o->window_s, o->after_s);
    if (cormp_eventlog_open(&r->rd, o->log_path) != CORMP_OK) {
        *err = "cannot open the log";
        return CORMP_ERR_IO;
    }
    r->write_files = o->out_dir != NULL;
    if (r->write_files && (st = open_outputs(r, err)) != CORMP_OK) {
        cormp_eventlog_close(&r->rd);
        (void)close_outputs(r, &dummy);
        return st;
    }
    if (o->speed > 0.0) {
        r->lcm = lcm_create(o->lcm_url);
        if (r->lcm == NULL) {
            *err = "lcm_create failed for the LCM URL";
            cormp_eventlog_close(&r->rd);
            (void)close_outputs(r, &dummy);
            return CORMP_ERR_IO;
        }
    }

    int64_t period = (int64_t)llround(1e6 / o->rate_hz);
    int64_t max_gap = (int64_t)llround(o->max_gap_s * 1e6);
    cormp_event_t ev;
    int have = cormp_eventlog_next(&r->rd, &ev);
    int failed = have < 0;
    if (have > 0) {
        int64_t t0 = ev.utime < 0 ? 0 : (ev.utime > UTIME_MAX_SANE ? UTIME_MAX_SANE : ev.utime);
        r->res.first_us = t0;
        r->wall0_ns = wall_ns();
        int64_t k = 0;
        /* Each pass runs one cycle; the log's events move the clock, and a
         * gap longer than max_gap jumps the cycle grid forward. */
        while (!failed) {
            int64_t t = t0 + k * period;
            /* Utimes outside [0, 2^62] never move the clock: handled at once. */
            while (have > 0 && (ev.utime <= t || ev.utime > UTIME_MAX_SANE)) {
                handle_event(r, &ev, t);
                have = cormp_eventlog_next(&r->rd, &ev);
            }
            if (have < 0) {
                failed = 1;
                break;
            }
            if (run_cycle(r, t) < 0) {
                failed = 1;
                break;
            }
            if (have == 0) {
                break;
            }
            if (o->stop != NULL && *o->stop) {
                r->res.interrupted = 1;
                break;
            }
            k++;
            if (ev.utime - (t0 + k * period) > max_gap) {
                int64_t k2 = (ev.utime - t0) / period;
                r->res.skipped_cycles += (uint64_t)(k2 - k);
                k = k2;
            }
        }
    } else {
        failed = have < 0;
    }
    r->res.ev.log = r->rd.st;
    cormp_eventlog_close(&r->rd);
    if (r->write_files) {
        /* Flush what the driver detection held back. */
        while (r->ring_count > 0) {
            ring_flush_one(r);
        }
    }
    r->res.lane_id_jumps = r->drv.lane_id_jumps;
    cormp_compare_finish(&r->cmp, r->res.agree);
    if (r->lcm != NULL) {
        lcm_destroy((lcm_t *)r->lcm);
        r->lcm = NULL;
    }
    if (r->write_files) {
        st = close_outputs(r, err);
        if (st != CORMP_OK) {
            return st;
        }
    }
    if (failed) {
        *err = "reading or writing failed during the replay";
        return CORMP_ERR_IO;
    }
    return CORMP_OK;
}
