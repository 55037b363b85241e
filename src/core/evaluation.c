/*
 * Phase 3, evaluation (paper, "Methodology", resources and eq. V): six
 * resources mu_j in [0, 1] for each feasible maneuver, their states, and the
 * profit V = sum_j w_j mu_j with the ROC weights of the profile.
 *
 *  SAFETY      min over samples k and objects of max(mu_lon, mu_lat):
 *              mu_lon = clamp(gap / d_RSS, 0, 1), gap = bumper-to-bumper distance
 *              minus (sigma_k pos_std + growth_mps t), d_RSS the RSS minimum safe
 *              longitudinal distance (rss_* parameters) with the rear vehicle the one
 *              behind; mu_lat = clamp(lateral clearance shrunk the same way / safe_lat_m).
 *              Computed with the collision pass in identification.c.
 *  COMFORT     min(mu_lin(peak |a_lon|; comfort_lon_full, comfort_lon_zero),
 *                  mu_lin(peak |a_lat|; comfort_lat_full, comfort_lat_zero)),
 *              mu_lin(x; f, z) = 1 for x <= f, 0 for x >= z, linear between.
 *  OBJECTIVE   progress over two horizons relative to driving at the reference speed:
 *                mu = [s_T + T v_eff] / (2 v_ref T), clamped to [0, 1],
 *                v_eff = min(v_pot, v_T + accel_mps2 T)
 *              s_T, v_T: distance and speed at the end of the horizon T; v_pot: the speed
 *              the reached lane lets the ego keep after it (its limit, or the speed of the
 *              nearest object ahead in that lane within crowd_ahead_m of the end position);
 *              v_eff: what the ego can be doing over the next horizon (its end speed plus
 *              one horizon of normal acceleration, capped by v_pot); v_ref: the highest limit
 *              of the ego lane and its neighbours, the same for all six maneuvers so that
 *              they are compared on one scale. The design's measure s_T / (v_lim T) is the
 *              first half; the second horizon is what tells a lane blocked by a stopped car
 *              80 m ahead, or by a slow lead, from a free one, and what makes crawling at
 *              walking pace after a stop a poor choice, which a 4 s horizon alone cannot.
 *  APRIORI     1 - lateral distance between the centres of L_ap and the reached lane
 *              / (ap_lanes_zero lane widths), the denominator halved (pull doubled)
 *              when a valid route needs L_ap within ap_urgent_m.
 *  ENERGY      dE = 1/2 m (v_b^2 - v_0^2) for the kinetic energy gained above v_0 =
 *              max(v_a, v_keep), 0 when the maneuver does not end above v_0;
 *              mu = 1 - dE / (1/2 m v_lim^2). v_a, v_b: speed at the start and the end;
 *              v_keep = min(v_pot, v_lim), the speed the reached lane lets the ego keep
 *              (v_pot as for OBJECTIVE). Kinetic energy is charged when it is gained
 *              beyond what the lane lets the ego keep, i.e. when it will have to be
 *              braked away again (accelerating toward a slower lead or a stopped
 *              obstacle, speeding up only to slow down); decelerating costs 0 (design).
 *              With the design's plain dE = 1/2 m (v_b^2 - v_a^2) every acceleration is a
 *              loss, and the Fuel-efficient profile (energy first) never moved off from a
 *              standstill: getting up to the lane's speed is the price of any progress,
 *              not a waste. The paper prints 1/2 m (v_b - v_a)^2, which is not a kinetic
 *              energy change (it charges 10->11 m/s like 0->1 m/s and is the same for
 *              speeding up and slowing down); the difference of squares is.
 *  CROWDEDNESS 1 - min(1, sum of weights of the objects predicted in the reached lane
 *              within [-crowd_behind_m, +crowd_ahead_m] of the ego's end position /
 *              crowd_ref); weight = class weight (truck 2, car/static/unknown 1,
 *              motorbike/bicycle/pedestrian 0.5) * exist_prob.
 * States: mu >= state_acquired ACQUIRED, >= state_desired DESIRED,
 * >= state_threatened THREATENED, else LOSS.
 */
#include <math.h>
#include <string.h>

#include "internal.h"

double cormp_mu_linear_down(double x, double full, double zero)
{
    if (x <= full) {
        return 1.0;
    }
    if (x >= zero) {
        return 0.0;
    }
    return (zero - x) / (zero - full);
}

double cormp_mu_comfort(const cormp_params_t *p, double a_lon_peak, double a_lat_peak)
{
    return cormp_min(cormp_mu_linear_down(fabs(a_lon_peak), p->comfort_lon_full_mps2, p->comfort_lon_zero_mps2),
                     cormp_mu_linear_down(fabs(a_lat_peak), p->comfort_lat_full_mps2, p->comfort_lat_zero_mps2));
}

double cormp_mu_objective(double dist_m, double v_end, double v_pot, double v_ref, double horizon_s,
                          double accel_mps2)
{
    double v_eff = cormp_min(v_pot, v_end + accel_mps2 * horizon_s);
    double reach = dist_m + horizon_s * cormp_max(0.0, v_eff);
    return cormp_clamp(reach / (2.0 * v_ref * horizon_s), 0.0, 1.0);
}

double cormp_mu_apriori(const cormp_params_t *p, double lateral_dist_m, double lane_width_m, int urgent)
{
    double zero = p->ap_lanes_zero * lane_width_m * (urgent ? 0.5 : 1.0);
    return cormp_clamp(1.0 - fabs(lateral_dist_m) / zero, 0.0, 1.0);
}

double cormp_mu_energy(const cormp_params_t *p, double v_start, double v_end, double v_keep, double v_limit)
{
    double v0 = cormp_max(v_start, cormp_min(v_keep, v_limit));
    double de = v_end > v0 ? 0.5 * p->mass_kg * (v_end * v_end - v0 * v0) : 0.0;
    double ref = 0.5 * p->mass_kg * v_limit * v_limit;
    return cormp_clamp(1.0 - de / ref, 0.0, 1.0);
}

double cormp_mu_crowd(const cormp_params_t *p, double weighted_count)
{
    return 1.0 - cormp_min(1.0, cormp_max(0.0, weighted_count) / p->crowd_ref);
}

double cormp_mu_safety_pair(const cormp_params_t *p, double gap_lon_m, double d_rss_m, double clear_lat_m)
{
    double mu_lat = cormp_clamp(clear_lat_m / p->safe_lat_m, 0.0, 1.0);
    double mu_lon;
    if (gap_lon_m <= 0.0) {
        mu_lon = 0.0;
    } else if (d_rss_m <= 0.0) {
        mu_lon = 1.0;
    } else {
        mu_lon = cormp_clamp(gap_lon_m / d_rss_m, 0.0, 1.0);
    }
    return cormp_max(mu_lon, mu_lat);
}

uint8_t cormp_state_of(const cormp_params_t *p, double mu)
{
    if (mu >= p->state_acquired) {
        return CORMP_S_ACQUIRED;
    }
    if (mu >= p->state_desired) {
        return CORMP_S_DESIRED;
    }
    if (mu >= p->state_threatened) {
        return CORMP_S_THREATENED;
    }
    return CORMP_S_LOSS;
}

void cormp_evaluate(const cormp_params_t *p, const cormp_world_t *w, const cormp_scene_t *sc, int m,
                    const double weights[CORMP_N_RESOURCES], cormp_eval_t *ev)
{
    const cormp_traj_t *tr = &sc->traj[m];
    int n = (int)sc->n_samples, i, r;
    double T = (double)(n - 1) * p->dt_s;
    const cormp_lane_t *lt, *lap, *l0;
    double vlim, s_end, v_sus, crowd = 0.0, nearest = 1e30, V = 0.0;
    int urgent;

    if (!ev->feasible) {
        for (r = 0; r < CORMP_N_RESOURCES; r++) {
            ev->mu[r] = 0.0;
            ev->state[r] = CORMP_S_LOSS;
        }
        ev->value = 0.0;
        return;
    }
    lt = &w->lane[tr->target_lane];
    lap = &w->lane[sc->ap_lane];
    l0 = &w->lane[sc->ego_lane];
    vlim = lt->speed_limit_mps;
    s_end = tr->s[n - 1];
    v_sus = vlim;
    for (i = 0; i < (int)sc->n_pred; i++) {
        const cormp_pred_t *pr = &sc->pred[i];
        double rel = pr->x[n - 1] - s_end;
        if (pr->lane_end != tr->target_lane) {
            continue;
        }
        if (rel >= -p->crowd_behind_m && rel <= p->crowd_ahead_m) {
            crowd += pr->weight;
        }
        if (rel > 0.0 && rel <= p->crowd_ahead_m && rel < nearest) {
            nearest = rel;
            v_sus = cormp_min(vlim, cormp_max(0.0, pr->vx));
        }
    }
    urgent = w->route.valid && w->route.dist_to_required_m < p->ap_urgent_m;

    ev->mu[CORMP_R_SAFETY] = cormp_clamp(tr->mu_safety, 0.0, 1.0);
    ev->mu[CORMP_R_COMFORT] = cormp_mu_comfort(p, tr->a_lon_peak_mps2, tr->a_lat_peak_mps2);
    {
        double v_ref = l0->speed_limit_mps;
        int rel;
        for (rel = -1; rel <= 1; rel += 2) {
            int l = cormp_lane_of_rel(sc, (int)l0->rel_index + rel);
            if (l >= 0) {
                v_ref = cormp_max(v_ref, w->lane[l].speed_limit_mps);
            }
        }
        ev->mu[CORMP_R_OBJECTIVE] = cormp_mu_objective(s_end, tr->v[n - 1], v_sus, v_ref, T, p->accel_mps2);
    }
    ev->mu[CORMP_R_APRIORI] =
        cormp_mu_apriori(p, cormp_lane_y(lap, 0.0) - cormp_lane_y(lt, 0.0), l0->width_m, urgent);
    ev->mu[CORMP_R_ENERGY] = cormp_mu_energy(p, tr->v[0], tr->v[n - 1], v_sus, vlim);
    ev->mu[CORMP_R_CROWDEDNESS] = cormp_mu_crowd(p, crowd);
    for (r = 0; r < CORMP_N_RESOURCES; r++) {
        ev->state[r] = cormp_state_of(p, ev->mu[r]);
        V += weights[r] * ev->mu[r];
    }
    ev->value = V;
}
