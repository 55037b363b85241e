/*
 * File writers of cormp-replay. Every number goes through num(): %.6g for
 * finite values, null (JSON) or empty (CSV) otherwise, so output never
 * depends on anything but the values.
 */
#include "output.h"

#include <math.h>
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

static void num(FILE *f, double v, int json)
{
    if (isfinite(v)) {
        /* -0 prints as 0: same bytes whatever the sign of a zero result */
        fprintf(f, "%.6g", v == 0.0 ? 0.0 : v);
    } else if (json) {
        fputs("null", f);
    }
}

void cormp_out_jsonl(FILE *f, const cormp_cycle_rec_t *r)
{
    fprintf(f, "{\"t_s\": %.4f, \"utime\": %lld, \"cycle\": %llu, \"decision\": \"%s\", \"fallback\": %u, "
               "\"lat_mode\": %u, \"target_speed_mps\": ",
            r->t_s, (long long)r->utime, (unsigned long long)r->cycle, cormp_out_maneuver_str(r->decision),
            (unsigned)r->fallback, (unsigned)r->lat_mode);
    num(f, r->target_speed_mps, 1);
    fputs(", \"accel_cmd_mps2\": ", f);
    num(f, r->accel_cmd_mps2, 1);
    fputs(", \"margin\": ", f);
    num(f, r->margin, 1);
    fputs(", \"ego_speed_mps\": ", f);
    num(f, r->ego_speed_mps, 1);
    fputs(", \"ego_accel_mps2\": ", f);
    num(f, r->ego_accel_mps2, 1);
    fprintf(f, ", \"ego_lane_id\": %ld, \"driver_lat\": \"%s\", \"driver_lon\": \"%s\", \"baselines\": {",
            (long)r->ego_lane_id, cormp_lat_dir_str(r->driver_lat), cormp_lon_dec_str(r->driver_lon));
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        fprintf(f, "%s\"%s\": \"%s\"", b ? ", " : "", cormp_baseline_str(b), cormp_lat_dir_str(r->bl_lat[b]));
    }
    fputs("}, \"baseline_speed\": {", f);
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        fprintf(f, "%s\"%s\": ", b ? ", " : "", cormp_baseline_str(b));
        num(f, r->bl_speed[b], 1);
    }
    fputs("}, \"maneuvers\": {", f);
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        const cormp_rec_eval_t *e = &r->m[m];
        fprintf(f, "%s\"%s\": {\"feasible\": %s, \"reject\": \"%s\", \"mu\": [", m ? ", " : "",
                cormp_out_maneuver_str(m), e->feasible ? "true" : "false", cormp_reject_str(e->reject));
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            if (k) {
                fputs(", ", f);
            }
            num(f, e->mu[k], 1);
        }
        fputs("], \"state\": [", f);
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            fprintf(f, "%s\"%s\"", k ? ", " : "", cormp_state_str(e->state[k]));
        }
        fputs("], \"V\": ", f);
        num(f, e->value, 1);
        fputc('}', f);
    }
    fputs("}}\n", f);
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
    fprintf(f, "%.4f,%lld,%llu,%s,%u,%u,", r->t_s, (long long)r->utime, (unsigned long long)r->cycle,
            cormp_out_maneuver_str(r->decision), (unsigned)r->fallback, (unsigned)r->lat_mode);
    num(f, r->target_speed_mps, 0);
    fputc(',', f);
    num(f, r->accel_cmd_mps2, 0);
    fputc(',', f);
    num(f, r->margin, 0);
    fputc(',', f);
    num(f, r->ego_speed_mps, 0);
    fputc(',', f);
    num(f, r->ego_accel_mps2, 0);
    fprintf(f, ",%ld,%s,%s", (long)r->ego_lane_id, cormp_lat_dir_str(r->driver_lat),
            cormp_lon_dec_str(r->driver_lon));
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        fprintf(f, ",%s", cormp_lat_dir_str(r->bl_lat[b]));
    }
    for (int b = 0; b < CORMP_N_BASELINES; b++) {
        fputc(',', f);
        num(f, r->bl_speed[b], 0);
    }
    for (int m = 0; m < CORMP_N_MANEUVERS; m++) {
        const cormp_rec_eval_t *e = &r->m[m];
        fputc(',', f);
        num(f, e->value, 0);
        fprintf(f, ",%u,%s", (unsigned)e->feasible, cormp_reject_str(e->reject));
        for (int k = 0; k < CORMP_N_RESOURCES; k++) {
            fputc(',', f);
            num(f, e->mu[k], 0);
        }
    }
    fputc('\n', f);
}

/* JSON string with the characters that need it escaped (channel names and
 * the log path come from outside). */
static void jstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (size_t i = 0; s[i] != '\0' && i < 4096; i++) {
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
            "  \"fallback_cycles\": %llu,\n  \"valid_cycles\": %llu,\n  \"skipped_cycles\": %llu,\n",
            (unsigned long long)res->cycles, dur, r->o.rate_hz, r->o.window_s,
            (unsigned long long)res->fallback_cycles, (unsigned long long)res->valid_cycles,
            (unsigned long long)res->skipped_cycles);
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
    fprintf(f, "\nCycles: %llu at %.6g Hz over %.1f s (%llu fallback, %llu skipped in gaps)\n",
            (unsigned long long)res->cycles, r->o.rate_hz, dur, (unsigned long long)res->fallback_cycles,
            (unsigned long long)res->skipped_cycles);
    fprintf(f, "\nDriver lane changes: %llu left, %llu right\n", (unsigned long long)res->driver_changes[0],
            (unsigned long long)res->driver_changes[1]);
    fprintf(f, "\nAgreement (proposed within %.6g s before to %.6g s after the driver's change)\n", r->o.window_s,
            r->o.after_s);
    fprintf(f, "  %-8s %12s %12s %12s %12s %10s %10s\n", "planner", "left match", "left lead s", "right match",
            "right lead s", "extra CLL", "extra CLR");
    for (int p = 0; p < CORMP_N_PLANNERS; p++) {
        const cormp_agree_t *a = &res->agree[p];
        char lm[32], rm[32];
        snprintf(lm, sizeof lm, "%u/%u", (unsigned)a->dir[0].matched, (unsigned)a->dir[0].driver);
        snprintf(rm, sizeof rm, "%u/%u", (unsigned)a->dir[1].matched, (unsigned)a->dir[1].driver);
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
