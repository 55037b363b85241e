/*
 * File writers of cormp-replay. Every per-cycle number goes through
 * put_num(), so output depends on nothing but the values.
 */
#include "output.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

const char *cormp_out_maneuver_str(int m)
{
    static const char *const names[CORMP_N_MANEUVERS] = {"CLL", "CLR", "KLA", "KLS", "KLD", "STOP"};
    return m >= 0 && m < CORMP_N_MANEUVERS ? names[m] : "STOP";
}

const char *cormp_out_resource_str(int r)
{
    static const char *const names[CORMP_N_RESOURCES] = {"safety",  "comfort", "objective",
                                                         "apriori", "energy",  "crowdedness"};
    return r >= 0 && r < CORMP_N_RESOURCES ? names[r] : "unknown";
}

/* A line is built in memory and written with one fwrite: printf's
 * floating-point path dominated the replay's time with outputs on. */
typedef struct {
    char b[8192];
    size_t n;
} line_t;

static void put(line_t *l, const char *s)
{
    for (size_t i = 0; s[i] != '\0' && l->n < sizeof l->b - 1; i++) {
        l->b[l->n++] = s[i];
    }
}

static void put_ch(line_t *l, char c)
{
    if (l->n < sizeof l->b - 1) {
        l->b[l->n++] = c;
    }
}

static void put_u64(line_t *l, uint64_t v)
{
    char d[24];
    int k = 0;
    do {
        d[k++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v > 0 && k < 24);
    while (k > 0) {
        put_ch(l, d[--k]);
    }
}

static void put_i64(line_t *l, int64_t v)
{
    if (v < 0) {
        put_ch(l, '-');
        put_u64(l, (uint64_t)0 - (uint64_t)v);
    } else {
        put_u64(l, (uint64_t)v);
    }
}

/*
 * Numbers: fixed point with at most `dec` decimals (6 for values, 4 for
 * t_s), trailing zeros dropped ("25", "0.517747", "-1.5"); magnitudes of
 * 1e12 and more in %.6g. The digits come from one llround of |v| * 10^dec,
 * so the text depends only on the value. Not finite: null in JSON, empty
 * in CSV.
 */
static void put_num(line_t *l, double v, int json, int dec)
{
    if (!isfinite(v)) {
        if (json) {
            put(l, "null");
        }
        return;
    }
    double a = fabs(v);
    if (a >= 1e12) {
        char tmp[40];
        (void)snprintf(tmp, sizeof tmp, "%.6g", v); /* %.6g of a finite double: at most 13 characters */
        put(l, tmp);
        return;
    }
    int64_t scale = dec == 4 ? 10000 : 1000000;
    int64_t q = llround(a * (double)scale);
    if (q == 0) {
        put_ch(l, '0');
        return;
    }
    if (v < 0.0) {
        put_ch(l, '-');
    }
    put_i64(l, q / scale);
    int64_t frac = q % scale;
    if (frac != 0) {
        char d[8] = {0};
        int nd = dec == 4 ? 4 : 6;
        for (int k = nd - 1; k >= 0; k--) {
            d[k] = (char)('0' + (int)(frac % 10));
            frac /= 10;
        }
        while (nd > 0 && d[nd - 1] == '0') {
            nd--;
        }
        put_ch(l, '.');
        for (int k = 0; k < nd; k++) {
            put_ch(l, d[k]);
        }
    }
}

static void key(line_t *l, const char *k)
{
    put(l, ", \"");
    put(l, k);
    put(l, "\": ");
}

static void qstr(line_t *l, const char *s)
{
    put_ch(l, '"');
    put(l, s);
    put_ch(l, '"');
}

static void flush_line(FILE *f, line_t *l)
{
    put_ch(l, '\n');
    (void)fwrite(l->b, 1, l->n, f);
    l->n = 0;
}

void cormp_out_jsonl(FILE *f, const cormp_cycle_rec_t *r)
{
    static line_t l;
    l.n = 0;
    put(&l, "{\"t_s\": ");
    put_num(&l, r->t_s, 1, 4);
    key(&l, "utime");
    put_i64(&l, r->utime);
    key(&l, "cycle");
    put_u64(&l, r->cycle);
    key(&l, "decision");
    qstr(&l, cormp_out_maneuver_str(r->decision));
    key(&l, "fallback");
    put_u64(&l, r->fallback);
    key(&l, "lat_mode");
    put_u64(&l, r->lat_mode);
    key(&l, "target_speed_mps");
    put_num(&l, r->target_speed_mps, 1, 6);
    key(&l, "accel_cmd_mps2");
    put_num(&l, r->accel_cmd_mps2, 1, 6);
    key(&l, "margin");
    put_num(&l, r->margin, 1, 6);
    key(&l, "ego_speed_mps");
    put_num(&l, r->ego_speed_mps, 1, 6);
    key(&l, "ego_accel_mps2");
    put_num(&l, r->ego_accel_mps2, 1, 6);
    key(&l, "ego_lane_id");
    put_i64(&l, r->ego_lane_id);
    key(&l, "driver_lat");
    qstr(&l, cormp_lat_dir_str(r->driver_lat));
    key(&l, "driver_lon");
    qstr(&l, cormp_lon_dec_str(r->driver_lon));
    put(&l, ", \"baselines\": {");
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        if (b) {
            put(&l, ", ");
        }
        qstr(&l, cormp_baseline_str(b));
        put(&l, ": ");
        qstr(&l, cormp_lat_dir_str(r->bl_lat[b]));
    }
    put(&l, "}, \"baseline_speed\": {");
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        if (b) {
            put(&l, ", ");
        }
        qstr(&l, cormp_baseline_str(b));
        put(&l, ": ");
        put_num(&l, r->bl_speed[b], 1, 6);
    }
    put(&l, "}, \"maneuvers\": {");
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        const cormp_rec_eval_t *e = &r->m[m];
        if (m) {
            put(&l, ", ");
        }
        qstr(&l, cormp_out_maneuver_str(m));
        put(&l, ": {\"feasible\": ");
        put(&l, e->feasible ? "true" : "false");
        key(&l, "reject");
        qstr(&l, cormp_reject_str(e->reject));
        put(&l, ", \"mu\": [");
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            if (k) {
                put(&l, ", ");
            }
            put_num(&l, e->mu[k], 1, 6);
        }
        put(&l, "], \"state\": [");
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            if (k) {
                put(&l, ", ");
            }
            qstr(&l, cormp_state_str(e->state[k]));
        }
        put(&l, "], \"V\": ");
        put_num(&l, e->value, 1, 6);
        put_ch(&l, '}');
    }
    put(&l, "}}");
    flush_line(f, &l);
}

void cormp_out_csv_header(FILE *f)
{
    fputs("t_s,utime,cycle,decision,fallback,lat_mode,target_speed_mps,accel_cmd_mps2,margin,ego_speed_mps,"
          "ego_accel_mps2,ego_lane_id,driver_lat,driver_lon",
          f);
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        fprintf(f, ",%s", cormp_baseline_str(b));
    }
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        fprintf(f, ",speed_%s", cormp_baseline_str(b));
    }
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        const char *mn = cormp_out_maneuver_str(m);
        fprintf(f, ",V_%s,feasible_%s,reject_%s", mn, mn, mn);
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            fprintf(f, ",mu_%s_%s", mn, cormp_out_resource_str(k));
        }
    }
    fputc('\n', f);
}

void cormp_out_csv(FILE *f, const cormp_cycle_rec_t *r)
{
    static line_t l;
    l.n = 0;
    put_num(&l, r->t_s, 0, 4);
    put_ch(&l, ',');
    put_i64(&l, r->utime);
    put_ch(&l, ',');
    put_u64(&l, r->cycle);
    put_ch(&l, ',');
    put(&l, cormp_out_maneuver_str(r->decision));
    put_ch(&l, ',');
    put_u64(&l, r->fallback);
    put_ch(&l, ',');
    put_u64(&l, r->lat_mode);
    const double sc[5] = {r->target_speed_mps, r->accel_cmd_mps2, r->margin, r->ego_speed_mps, r->ego_accel_mps2};
    for (int i = 0; i < 5; i++) {
        put_ch(&l, ',');
        put_num(&l, sc[i], 0, 6);
    }
    put_ch(&l, ',');
    put_i64(&l, r->ego_lane_id);
    put_ch(&l, ',');
    put(&l, cormp_lat_dir_str(r->driver_lat));
    put_ch(&l, ',');
    put(&l, cormp_lon_dec_str(r->driver_lon));
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        put_ch(&l, ',');
        put(&l, cormp_lat_dir_str(r->bl_lat[b]));
    }
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        put_ch(&l, ',');
        put_num(&l, r->bl_speed[b], 0, 6);
    }
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        const cormp_rec_eval_t *e = &r->m[m];
        put_ch(&l, ',');
        put_num(&l, e->value, 0, 6);
        put_ch(&l, ',');
        put_u64(&l, e->feasible);
        put_ch(&l, ',');
        put(&l, cormp_reject_str(e->reject));
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            put_ch(&l, ',');
            put_num(&l, e->mu[k], 0, 6);
        }
    }
    flush_line(f, &l);
}

/* JSON string with the characters that need it escaped (channel names and
 * the log path come from outside). */
static void jstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (size_t i = 0; i < 4096 && s[i] != '\0'; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\') {
            fputc('\\', f);
            fputc(c, f);
        } else if (c < 0x20) {
            fprintf(f, "\\u%04x", (unsigned)c);
        } else {
            fputc(c, f);
        }
    }
    fputc('"', f);
}

void cormp_out_summary_json(FILE *f, const cormp_replay_t *r)
{
    const cormp_replay_result_t *res = &r->res;
    const cormp_replay_events_t *ev = &res->ev;
    fputs("{\n  \"log\": ", f);
    jstr(f, r->o.log_path);
    fprintf(f, ",\n  \"events\": {\"read\": %llu, \"used\": %llu, \"rejected\": %llu, \"rejected_by_reason\": {",
            (unsigned long long)ev->read, (unsigned long long)ev->used, (unsigned long long)ev->rejected);
    int first_ch = 1;
    for (int c = 0; c < CORMP_N_CHANNELS; c++) {
        int any = 0;
        for (int k = 0; k < CORMP_N_RX_REASONS; k++) {
            if (ev->rejected_by[c][k] == 0) {
                continue;
            }
            if (!any) {
                fputs(first_ch ? "" : ", ", f);
                jstr(f, r->o.adcfg.name[c]);
                fputs(": {", f);
                any = 1;
                first_ch = 0;
            } else {
                fputs(", ", f);
            }
            fprintf(f, "\"%s\": %llu", cormp_rx_reason_str(k), (unsigned long long)ev->rejected_by[c][k]);
        }
        if (any) {
            fputc('}', f);
        }
    }
    fprintf(f,
            "}, \"other_channels\": %llu, \"truncated\": %llu, \"garbage_bytes\": %llu, \"backwards_utime\": %llu, "
            "\"oversize\": %llu, \"resyncs\": %llu, \"output_channels_in_input\": %llu, "
            "\"utime_out_of_range\": %llu},\n",
            (unsigned long long)ev->other_channels, (unsigned long long)ev->log.truncated,
            (unsigned long long)ev->log.garbage_bytes, (unsigned long long)ev->log.backwards_utime,
            (unsigned long long)ev->log.oversize, (unsigned long long)ev->log.resyncs,
            (unsigned long long)ev->output_channels, (unsigned long long)ev->utime_out_of_range);
    double dur = res->cycles > 0 ? (double)(res->last_us - res->first_us) * 1e-6 : 0.0;
    fprintf(f,
            "  \"cycles\": %llu,\n  \"duration_s\": %.4f,\n  \"rate_hz\": %.6g,\n  \"window_s\": %.6g,\n"
            "  \"fallback_cycles\": %llu,\n  \"valid_cycles\": %llu,\n  \"skipped_cycles\": %llu,\n"
            "  \"interrupted\": %s,\n",
            (unsigned long long)res->cycles, dur, r->o.rate_hz, r->o.window_s,
            (unsigned long long)res->fallback_cycles, (unsigned long long)res->valid_cycles,
            (unsigned long long)res->skipped_cycles, res->interrupted ? "true" : "false");
    fprintf(f, "  \"driver\": {\"lane_changes_left\": %llu, \"lane_changes_right\": %llu, \"lane_id_jumps\": %llu},\n",
            (unsigned long long)res->driver_changes[0], (unsigned long long)res->driver_changes[1],
            (unsigned long long)res->lane_id_jumps);
    fputs("  \"agreement\": {", f);
    static const char *const dn[2] = {"left", "right"};
    for (int p = 0; p < CORMP_N_PLANNERS; p++) {
        const cormp_agree_t *a = &res->agree[p];
        fprintf(f, "%s\n    \"%s\": {", p ? "," : "", cormp_planner_str(p));
        for (int d = 0; d < 2; d++) {
            fprintf(f, "\"%s\": {\"driver\": %u, \"matched\": %u, \"share\": %.4f, \"mean_lead_s\": %.4f}, ", dn[d],
                    (unsigned)a->dir[d].driver, (unsigned)a->dir[d].matched, a->dir[d].share, a->dir[d].mean_lead_s);
        }
        fprintf(f, "\"proposed_not_made\": {\"left\": %u, \"right\": %u}, \"proposals\": {\"left\": %u, \"right\": %u}}",
                (unsigned)a->proposed_not_made[0], (unsigned)a->proposed_not_made[1], (unsigned)a->episodes[0],
                (unsigned)a->episodes[1]);
    }
    fputs("\n  },\n  \"efficiency\": {", f);
    for (int row = 0; row < CORMP_N_EFF; row++) {
        fprintf(f, "%s\n    \"%s\": {\"avg_speed_mps\": %.4f, \"avg_accel_mps2\": %.4f}", row ? "," : "",
                cormp_eff_row_str(row), cormp_compare_avg_speed(&r->cmp, row), cormp_compare_avg_accel(&r->cmp, row));
    }
    fputs("\n  }\n}\n", f);
}

void cormp_out_summary_txt(FILE *f, const cormp_replay_t *r)
{
    const cormp_replay_result_t *res = &r->res;
    const cormp_replay_events_t *ev = &res->ev;
    double dur = res->cycles > 0 ? (double)(res->last_us - res->first_us) * 1e-6 : 0.0;
    fprintf(f, "cormp-replay summary\n  log: %s\n", r->o.log_path);
    fprintf(f, "\nEvents: %llu read = %llu used + %llu rejected + %llu other channels\n", (unsigned long long)ev->read,
            (unsigned long long)ev->used, (unsigned long long)ev->rejected, (unsigned long long)ev->other_channels);
    for (int c = 0; c < CORMP_N_CHANNELS; c++) {
        for (int k = 0; k < CORMP_N_RX_REASONS; k++) {
            if (ev->rejected_by[c][k] > 0) {
                fprintf(f, "  rejected on %s: %llu %s\n", r->o.adcfg.name[c], (unsigned long long)ev->rejected_by[c][k],
                        cormp_rx_reason_str(k));
            }
        }
    }
    fprintf(f, "  log damage: %llu truncated record(s), %llu garbage bytes (%llu resyncs), %llu oversize, "
               "%llu utimes going backwards\n",
            (unsigned long long)ev->log.truncated, (unsigned long long)ev->log.garbage_bytes,
            (unsigned long long)ev->log.resyncs, (unsigned long long)ev->log.oversize,
            (unsigned long long)ev->log.backwards_utime);
    fprintf(f, "\nCycles: %llu at %.6g Hz over %.1f s (%llu fallback, %llu skipped in gaps)%s\n",
            (unsigned long long)res->cycles, r->o.rate_hz, dur, (unsigned long long)res->fallback_cycles,
            (unsigned long long)res->skipped_cycles, res->interrupted ? ", interrupted" : "");
    fprintf(f, "\nDriver lane changes: %llu left, %llu right\n", (unsigned long long)res->driver_changes[0],
            (unsigned long long)res->driver_changes[1]);
    fprintf(f, "\nAgreement (proposed within %.6g s before to %.6g s after the driver's change)\n", r->o.window_s,
            r->o.after_s);
    fprintf(f, "  %-8s %12s %12s %12s %12s %10s %10s\n", "planner", "left match", "left lead s", "right match",
            "right lead s", "extra CLL", "extra CLR");
    for (int p = 0; p < CORMP_N_PLANNERS; p++) {
        const cormp_agree_t *a = &res->agree[p];
        char lm[32], rm[32];
        /* two 32-bit numbers and a slash: at most 21 characters of 32 */
        (void)snprintf(lm, sizeof lm, "%u/%u", (unsigned)a->dir[0].matched, (unsigned)a->dir[0].driver);
        (void)snprintf(rm, sizeof rm, "%u/%u", (unsigned)a->dir[1].matched, (unsigned)a->dir[1].driver);
        fprintf(f, "  %-8s %12s %12.2f %12s %12.2f %10u %10u\n", cormp_planner_str(p), lm, a->dir[0].mean_lead_s, rm,
                a->dir[1].mean_lead_s, (unsigned)a->proposed_not_made[0], (unsigned)a->proposed_not_made[1]);
    }
    fprintf(f, "\nEfficiency (over %llu valid cycles)\n  %-8s %18s %22s\n", (unsigned long long)res->valid_cycles,
            "method", "avg speed (m/s)", "avg accel (m/s^2)");
    for (int row = 0; row < CORMP_N_EFF; row++) {
        fprintf(f, "  %-8s %18.3f %22.3f\n", cormp_eff_row_str(row), cormp_compare_avg_speed(&r->cmp, row),
                cormp_compare_avg_accel(&r->cmp, row));
    }
}
