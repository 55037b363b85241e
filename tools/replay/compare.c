/*
 * Agreement and efficiency; definitions in compare.h.
 */
#include "compare.h"

#include <string.h>

void cormp_compare_init(cormp_compare_t *c, double window_s, double after_s)
{
    memset(c->n_change, 0, sizeof c->n_change);
    memset(c->n_ep, 0, sizeof c->n_ep);
    memset(c->open, 0, sizeof c->open);
    memset(c->speed_sum, 0, sizeof c->speed_sum);
    memset(c->accel_sum, 0, sizeof c->accel_sum);
    c->dropped = 0;
    c->n_eff = 0;
    c->window_s = window_s;
    c->after_s = after_s;
}

static int dir_index(uint8_t dir)
{
    return dir == CORMP_LAT_CLL ? 0 : (dir == CORMP_LAT_CLR ? 1 : -1);
}

void cormp_compare_driver_change(cormp_compare_t *c, uint8_t dir, int64_t utime_us)
{
    int d = dir_index(dir);
    if (d < 0) {
        return;
    }
    if (c->n_change[d] >= CORMP_CMP_MAX_CHANGES) {
        c->dropped++;
        return;
    }
    c->change_us[d][c->n_change[d]++] = utime_us;
}

void cormp_compare_proposals(cormp_compare_t *c, int64_t utime_us, const uint8_t lat[CORMP_N_PLANNERS])
{
    for (int p = 0; p < CORMP_N_PLANNERS; p++) {
        for (int d = 0; d < 2; d++) {
            int on = dir_index(lat[p]) == d;
            if (on && c->open[p][d]) {
                c->ep[p][d][c->n_ep[p][d] - 1].end_us = utime_us;
            } else if (on) {
                if (c->n_ep[p][d] >= CORMP_CMP_MAX_EPISODES) {
                    c->dropped++;
                    continue;
                }
                cormp_episode_t *e = &c->ep[p][d][c->n_ep[p][d]++];
                e->start_us = utime_us;
                e->end_us = utime_us;
                c->open[p][d] = 1;
            } else {
                c->open[p][d] = 0;
            }
        }
    }
}

void cormp_compare_efficiency(cormp_compare_t *c, const double speed[CORMP_N_EFF], const double accel[CORMP_N_EFF])
{
    for (int r = 0; r < CORMP_N_EFF; r++) {
        c->speed_sum[r] += speed[r];
        c->accel_sum[r] += accel[r];
    }
    c->n_eff++;
}

void cormp_compare_finish(cormp_compare_t *c, cormp_agree_t agree[CORMP_N_PLANNERS])
{
    int64_t win = (int64_t)(c->window_s * 1e6 + 0.5);
    int64_t after = (int64_t)(c->after_s * 1e6 + 0.5);
    memset(c->open, 0, sizeof c->open);
    for (int p = 0; p < CORMP_N_PLANNERS; p++) {
        for (int d = 0; d < 2; d++) {
            const cormp_episode_t *ep = c->ep[p][d];
            uint32_t n_ep = c->n_ep[p][d];
            const int64_t *ch = c->change_us[d];
            uint32_t n_ch = c->n_change[d];
            cormp_agree_dir_t *a = &agree[p].dir[d];
            a->driver = n_ch;
            a->matched = 0;
            double lead_sum = 0.0;
            /* Both lists are in time order and episodes are disjoint: two pointers. */
            uint32_t j = 0;
            for (uint32_t i = 0; i < n_ch; i++) {
                int64_t lo = ch[i] - win, hi = ch[i] + after;
                while (j < n_ep && ep[j].end_us < lo) {
                    j++;
                }
                if (j < n_ep && ep[j].start_us <= hi) {
                    int64_t first = ep[j].start_us > lo ? ep[j].start_us : lo;
                    a->matched++;
                    lead_sum += (double)(ch[i] - first) * 1e-6;
                }
            }
            a->share = n_ch > 0 ? (double)a->matched / (double)n_ch : 0.0;
            a->mean_lead_s = a->matched > 0 ? lead_sum / (double)a->matched : 0.0;
            uint32_t not_made = 0, i = 0;
            for (j = 0; j < n_ep; j++) {
                while (i < n_ch && ch[i] + after < ep[j].start_us) {
                    i++;
                }
                if (!(i < n_ch && ch[i] - win <= ep[j].end_us)) {
                    not_made++;
                }
            }
            agree[p].proposed_not_made[d] = not_made;
            agree[p].episodes[d] = n_ep;
        }
    }
}

double cormp_compare_avg_speed(const cormp_compare_t *c, int row)
{
    return c->n_eff > 0 && row >= 0 && row < CORMP_N_EFF ? c->speed_sum[row] / (double)c->n_eff : 0.0;
}

double cormp_compare_avg_accel(const cormp_compare_t *c, int row)
{
    return c->n_eff > 0 && row >= 0 && row < CORMP_N_EFF ? c->accel_sum[row] / (double)c->n_eff : 0.0;
}

const char *cormp_planner_str(int p)
{
    static const char *const names[CORMP_N_PLANNERS] = {"cormp", "mobil", "sm1", "utility"};
    return p >= 0 && p < CORMP_N_PLANNERS ? names[p] : "unknown";
}

const char *cormp_eff_row_str(int r)
{
    return r == CORMP_EFF_DRIVER ? "driver" : cormp_planner_str(r - 1);
}
