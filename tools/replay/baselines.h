/*
 * Baseline maneuver planners run beside cormp in the same replay, on the same
 * world and reusing identification's trajectories and feasibility
 * (cormp_output_t.eval[]: feasible flag, target speed, acceleration, Bezier
 * path, TTC and gap). Each gives a lateral decision (NLC / CLL / CLR), a
 * target speed and a commanded acceleration per cycle.
 *
 * MOBIL + IDM (Kesting, Treiber, Helbing 2007; IDM: Treiber et al. 2000):
 *   IDM a = a_max [1 - (v/v0)^delta - (s_star / s)^2], s_star = s0 + v T + v dv / (2 sqrt(a_max b)),
 *   v0 = the lane's speed limit. Standard parameters: a_max 1.0 m/s^2, b 1.5 m/s^2,
 *   T 1.5 s, s0 2 m, delta 4; MOBIL politeness p 0.25 (range 0..0.5), threshold
 *   a_th 0.2 m/s^2, safety b_safe 4 m/s^2 (the new follower may not have to brake
 *   harder). Symmetric rule: change if
 *   a~_c - a_c + p [(a~_n - a_n) + (a~_o - a_o)] > a_th, only to lanes whose
 *   lane change cormp's identification found feasible; the larger incentive
 *   wins, a tie goes left. Target speed: v + a_IDM * horizon, kept within
 *   [0, max(v, v0)]; commanded acceleration: a_IDM within the hard bounds.
 *
 * CommonRoad SM1-style cost (CommonRoad benchmark cost function SM1):
 *   J = 50 J_A + 50 J_SA + 50 J_SR + 1 J_L + 20 J_V + 50 J_O over the horizon,
 *   J_A = int a^2, J_SA = int delta^2 (steering angle from the path curvature,
 *   delta = atan(wheelbase kappa), wheelbase 2.7 m), J_SR = int delta_dot^2,
 *   J_L = path length travelled, J_V = int (v - v_limit)^2 (limit of the
 *   maneuver's target lane), J_O = int (theta - theta_lane)^2 (path heading
 *   minus the target lane's heading). argmin over the feasible maneuvers.
 *
 * Utility planner: U = 0.4 safety + 0.3 time + 0.2 comfort + 0.1 a-priori,
 *   safety = min(1, TTC / 6 s) * min(1, gap / (s0 + v T)),
 *   time = distance travelled / (speed limit * horizon), capped at 1,
 *   comfort = 1 - 0.5 min(1, |a_lon| / 3.5) - 0.5 min(1, max |a_lat| / 2.0),
 *   a-priori = 1 - min(1, |target lane - a-priori lane| / 2).
 *   argmax over the feasible maneuvers.
 *
 * Ties in SM1 and utility (within 1e-9) go to the first maneuver of the
 * order KLS, KLA, KLD, CLL, CLR, STOP. When no maneuver is feasible (or the
 * cycle was a fallback) every baseline says NLC with cormp's fallback speed
 * and acceleration.
 */
#ifndef CORMP_REPLAY_BASELINES_H
#define CORMP_REPLAY_BASELINES_H

#include <stdint.h>

#include "cormp/cormp.h"

typedef enum { CORMP_BL_MOBIL = 0, CORMP_BL_SM1 = 1, CORMP_BL_UTILITY = 2, CORMP_N_BASELINES = 3 } cormp_baseline_id_t;

typedef struct {
    /* IDM */
    double idm_a_mps2, idm_b_mps2, idm_T_s, idm_s0_m, idm_delta;
    /* MOBIL */
    double mobil_p, mobil_a_th_mps2, mobil_b_safe_mps2;
    /* SM1 weights */
    double sm1_w_a, sm1_w_sa, sm1_w_sr, sm1_w_l, sm1_w_v, sm1_w_o;
    double wheelbase_m;
    /* utility weights and references */
    double u_w_safety, u_w_time, u_w_comfort, u_w_apriori;
    double u_ttc_ref_s;
} cormp_baseline_params_t;

typedef struct {
    uint8_t lat;              /* cormp_lat_dir_t */
    int8_t maneuver;          /* chosen cormp_maneuver_t (MOBIL: the lane change or KLS; -1 none feasible) */
    double target_speed_mps;
    double accel_mps2;
    double score;             /* MOBIL: incentive of the chosen change (0 for NLC); SM1: cost; utility: U */
} cormp_baseline_decision_t;

void cormp_baseline_params_default(cormp_baseline_params_t *p);

/* IDM acceleration of a vehicle at speed v behind a leader at speed v_lead
 * with bumper gap s (s <= 0 or no leader: pass has_lead 0 for free road). */
double cormp_idm_accel(const cormp_baseline_params_t *p, double v, double v0, int has_lead, double v_lead,
                       double s);

/*
 * Run the three baselines on one cycle. valid 0 (fallback cycle): every
 * baseline returns NLC with out's speed and acceleration.
 */
void cormp_baselines_run(const cormp_baseline_params_t *bp, const cormp_params_t *cp, const cormp_world_t *w,
                         const cormp_output_t *out, int valid, cormp_baseline_decision_t dec[CORMP_N_BASELINES]);

const char *cormp_baseline_str(int b); /* "mobil", "sm1", "utility" */

#endif /* CORMP_REPLAY_BASELINES_H */
