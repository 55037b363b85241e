/*
 * Unit tests of the core: ROC weights, every mu function at its anchors,
 * parameter validation, each feasibility rule rejecting with its reason,
 * the lateral commitment, and every kind of bad input.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cormp/cormp.h"
#include "internal.h"

static cormp_ctx_t ctx;
static cormp_world_t w;
static cormp_output_t out;
static cormp_params_t P;
static int64_t now_us;

#define NEAR(a, b, eps) assert_true(fabs((double)(a) - (double)(b)) <= (eps))

/* A straight road of n lanes, 3.5 m wide, ego in lane `ego` (0 = rightmost),
 * limit 20 m/s, dashed lines between lanes, the ego at 15 m/s. */
static void road(int n, int ego)
{
    int i;
    cormp_world_clear(&w);
    w.utime_us = 5000000;
    w.ego.speed_mps = 15.0;
    w.ego.length_m = 4.6;
    w.ego.width_m = 1.9;
    w.n_lane = (uint16_t)n;
    for (i = 0; i < n; i++) {
        cormp_lane_t *l = &w.lane[i];
        l->id = 200 + i;
        l->rel_index = (int8_t)(i - ego);
        l->c[0] = 3.5 * (double)(i - ego);
        l->x_start_m = -100.0;
        l->x_end_m = 400.0;
        l->width_m = 3.5;
        l->speed_limit_mps = 20.0;
        l->mark_left = i == n - 1 ? CORMP_MARK_ROAD_EDGE : CORMP_MARK_DASHED;
        l->mark_right = i == 0 ? CORMP_MARK_ROAD_EDGE : CORMP_MARK_DASHED;
        l->type = CORMP_LANE_DRIVING;
    }
}

static cormp_object_t *add_obj(uint8_t cls, double x, double y, double vx, double vy)
{
    cormp_object_t *o = &w.obj[w.n_obj];
    memset(o, 0, sizeof *o);
    o->id = 1000u + w.n_obj;
    o->cls = cls;
    o->x_m = x;
    o->y_m = y;
    o->vx_mps = vx;
    o->vy_mps = vy;
    o->length_m = cls == CORMP_CLASS_PEDESTRIAN ? 0.6 : 4.6;
    o->width_m = cls == CORMP_CLASS_PEDESTRIAN ? 0.6 : 1.9;
    o->exist_prob = 1.0;
    o->pos_std_m = 0.1;
    w.n_obj++;
    return o;
}

static int setup(void **state)
{
    (void)state;
    cormp_params_default(&P);
    assert_int_equal(cormp_init(&ctx, &P), CORMP_OK);
    now_us = 1000000;
    return 0;
}

static cormp_status_t step(void)
{
    now_us += 100000;
    return cormp_step(&ctx, &w, now_us, &out);
}

static int rej(int m)
{
    if (getenv("CORMP_TEST_VERBOSE") != NULL) {
        char buf[600];
        (void)cormp_explain(&out, buf, (int)sizeof buf);
        print_message("%s | ttc %.2f\n", buf, out.eval[m].ttc_min_s);
    }
    return out.eval[m].reject;
}

/* ---------------- ROC weights and profiles ---------------- */

static void roc_weights_for_six_resources_match_the_paper_to_1e4(void **state)
{
    const uint8_t rank[6] = {1, 2, 3, 4, 5, 6};
    const double expect[6] = {0.4083, 0.2417, 0.1583, 0.1028, 0.0611, 0.0278};
    double wt[6], sum = 0.0;
    int i;
    (void)state;
    assert_int_equal(cormp_roc_weights(rank, wt), CORMP_OK);
    for (i = 0; i < 6; i++) {
        NEAR(wt[i], expect[i], 1e-4);
        sum += wt[i];
    }
    NEAR(sum, 1.0, 1e-12);
}

static void roc_weights_follow_a_custom_ranking_and_refuse_a_non_permutation(void **state)
{
    const uint8_t rank[6] = {6, 5, 4, 3, 2, 1};
    const uint8_t dup[6] = {1, 1, 3, 4, 5, 6};
    const uint8_t zero[6] = {0, 2, 3, 4, 5, 6};
    double wt[6];
    (void)state;
    assert_int_equal(cormp_roc_weights(rank, wt), CORMP_OK);
    NEAR(wt[CORMP_R_CROWDEDNESS], 0.4083, 1e-4);
    NEAR(wt[CORMP_R_SAFETY], 0.0278, 1e-4);
    assert_int_equal(cormp_roc_weights(dup, wt), CORMP_ERR_RANGE);
    assert_int_equal(cormp_roc_weights(zero, wt), CORMP_ERR_RANGE);
}

static void profiles_rank_resources_as_in_the_paper_table(void **state)
{
    uint8_t r[6];
    (void)state;
    assert_int_equal(cormp_profile_rank(CORMP_PROFILE_REGULAR, r), CORMP_OK);
    assert_int_equal(r[CORMP_R_SAFETY], 1);
    assert_int_equal(r[CORMP_R_CROWDEDNESS], 6);
    assert_int_equal(cormp_profile_rank(CORMP_PROFILE_AGGRESSIVE, r), CORMP_OK);
    assert_int_equal(r[CORMP_R_OBJECTIVE], 1);
    assert_int_equal(r[CORMP_R_SAFETY], 2);
    assert_int_equal(cormp_profile_rank(CORMP_PROFILE_FUEL_EFFICIENT, r), CORMP_OK);
    assert_int_equal(r[CORMP_R_ENERGY], 1);
    assert_int_equal(r[CORMP_R_OBJECTIVE], 5);
    assert_int_equal(cormp_profile_rank(CORMP_PROFILE_CUSTOM, r), CORMP_ERR_ENUM);
    assert_int_equal(cormp_profile_parse("aggressive"), CORMP_PROFILE_AGGRESSIVE);
    assert_int_equal(cormp_profile_parse("Fuel-Efficient"), CORMP_PROFILE_FUEL_EFFICIENT);
    assert_int_equal(cormp_profile_parse("sporty"), -1);
    assert_string_equal(cormp_profile_str(CORMP_PROFILE_REGULAR), "REGULAR");
}

static void custom_profile_uses_its_own_ranking(void **state)
{
    cormp_params_t p;
    const uint8_t rank[6] = {2, 1, 3, 4, 5, 6};
    (void)state;
    cormp_params_default(&p);
    p.profile = CORMP_PROFILE_CUSTOM;
    memcpy(p.rank, rank, sizeof rank);
    assert_int_equal(cormp_init(&ctx, &p), CORMP_OK);
    NEAR(ctx.weights[CORMP_R_COMFORT], 0.4083, 1e-4);
    p.rank[1] = 2; /* not a permutation any more */
    assert_int_equal(cormp_set_params(&ctx, &p), CORMP_ERR_CONFIG);
}

/* ---------------- parameters ---------------- */

static void default_parameters_are_valid(void **state)
{
    const char *bad = "x";
    (void)state;
    assert_int_equal(cormp_params_validate(&P, &bad), CORMP_OK);
    assert_null(bad);
}

static void bad_parameters_are_refused_with_the_field_name(void **state)
{
    cormp_params_t p;
    const char *bad = NULL;
    (void)state;
    p = P;
    p.ttc_min_s = (double)NAN;
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_NOT_FINITE);
    assert_string_equal(bad, "ttc_min_s");
    p = P;
    p.rate_hz = 0.0;
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "rate_hz");
    p = P;
    p.dt_s = 0.01; /* 401 samples: more than the scratch holds */
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "dt_s");
    p = P;
    p.comfort_lon_zero_mps2 = 0.5;
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_CONFIG);
    p = P;
    p.profile = 9;
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "profile");
    p = P;
    p.state_desired = 0.9;
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_CONFIG);
    p = P;
    p.lc_abortable = 0.5; /* a yes or no */
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_ERR_CONFIG);
    assert_string_equal(bad, "lc_abortable");
    p.lc_abortable = 0.0;
    assert_int_equal(cormp_params_validate(&p, &bad), CORMP_OK);
    assert_int_equal(cormp_params_validate(NULL, &bad), CORMP_ERR_NULL);
    /* init with bad params: defaults kept, error returned */
    p = P;
    p.a_min_mps2 = 1.0;
    assert_int_equal(cormp_init(&ctx, &p), CORMP_ERR_CONFIG);
    NEAR(ctx.params.a_min_mps2, -6.0, 1e-12);
}

/* ---------------- mu functions at their anchors ---------------- */

static void comfort_mu_is_one_at_full_anchor_zero_at_zero_anchor_linear_between(void **state)
{
    (void)state;
    NEAR(cormp_mu_comfort(&P, 0.0, 0.0), 1.0, 1e-12);
    NEAR(cormp_mu_comfort(&P, 1.0, 0.5), 1.0, 1e-12);   /* both full anchors */
    NEAR(cormp_mu_comfort(&P, 3.5, 0.0), 0.0, 1e-12);   /* lon zero anchor */
    NEAR(cormp_mu_comfort(&P, 0.0, 2.0), 0.0, 1e-12);   /* lat zero anchor */
    NEAR(cormp_mu_comfort(&P, 2.25, 0.0), 0.5, 1e-12);  /* lon midpoint */
    NEAR(cormp_mu_comfort(&P, 0.0, 1.25), 0.5, 1e-12);  /* lat midpoint */
    NEAR(cormp_mu_comfort(&P, -2.25, 1.25), 0.5, 1e-12); /* min of the two, sign ignored */
    NEAR(cormp_mu_linear_down(5.0, 1.0, 3.0), 0.0, 1e-12);
}

static void objective_mu_is_one_at_the_limit_and_zero_standing_still(void **state)
{
    (void)state;
    /* 4 s at the 20 m/s limit in a free lane */
    NEAR(cormp_mu_objective(80.0, 20.0, 20.0, 20.0, 4.0, 1.0), 1.0, 1e-12);
    /* standing still behind a stopped obstacle */
    NEAR(cormp_mu_objective(0.0, 0.0, 0.0, 20.0, 4.0, 1.0), 0.0, 1e-12);
    /* half the limit with a lead at half the limit: half */
    NEAR(cormp_mu_objective(40.0, 10.0, 10.0, 20.0, 4.0, 1.0), 0.5, 1e-12);
    /* at the limit but the lane is blocked (potential 0): only the horizon counts */
    NEAR(cormp_mu_objective(80.0, 20.0, 0.0, 20.0, 4.0, 1.0), 0.5, 1e-12);
    /* at 10 m/s in a free lane: the next horizon may reach 14 m/s */
    NEAR(cormp_mu_objective(40.0, 10.0, 20.0, 20.0, 4.0, 1.0), (40.0 + 56.0) / 160.0, 1e-12);
}

static void apriori_mu_is_one_in_the_lane_zero_at_ap_lanes_zero_widths_and_doubles_when_urgent(void **state)
{
    (void)state;
    NEAR(cormp_mu_apriori(&P, 0.0, 3.5, 0), 1.0, 1e-12);
    NEAR(cormp_mu_apriori(&P, 3.5, 3.5, 0), 0.5, 1e-12);
    NEAR(cormp_mu_apriori(&P, -7.0, 3.5, 0), 0.0, 1e-12);
    NEAR(cormp_mu_apriori(&P, 3.5, 3.5, 1), 0.0, 1e-12);
    NEAR(cormp_mu_apriori(&P, 1.75, 3.5, 1), 0.5, 1e-12);
}

static void energy_mu_charges_kinetic_energy_gained_beyond_what_the_lane_keeps(void **state)
{
    (void)state;
    /* nothing ahead (v_keep = limit): getting up to the limit costs nothing */
    NEAR(cormp_mu_energy(&P, 0.0, 20.0, 20.0, 20.0), 1.0, 1e-12);
    NEAR(cormp_mu_energy(&P, 15.0, 5.0, 0.0, 20.0), 1.0, 1e-12); /* decelerating: 0 J */
    /* a stopped obstacle ahead (v_keep = 0): 0 to the limit is all of it */
    NEAR(cormp_mu_energy(&P, 0.0, 20.0, 0.0, 20.0), 0.0, 1e-12);
    /* 10 -> 14.142 m/s behind a 10 m/s lead adds 1/2 m (200 - 100) = 1/4 of 1/2 m 400 */
    NEAR(cormp_mu_energy(&P, 10.0, sqrt(200.0), 10.0, 20.0), 0.75, 1e-9);
    /* only the part above the lead's speed counts: 5 -> 14.142 behind a 10 m/s lead */
    NEAR(cormp_mu_energy(&P, 5.0, sqrt(200.0), 10.0, 20.0), 0.75, 1e-9);
    NEAR(cormp_mu_energy(&P, 10.0, 10.0, 0.0, 20.0), 1.0, 1e-12);
}

static void crowdedness_mu_is_one_empty_and_zero_at_crowd_ref(void **state)
{
    (void)state;
    NEAR(cormp_mu_crowd(&P, 0.0), 1.0, 1e-12);
    NEAR(cormp_mu_crowd(&P, 3.0), 0.5, 1e-12);
    NEAR(cormp_mu_crowd(&P, 6.0), 0.0, 1e-12);
    NEAR(cormp_mu_crowd(&P, 12.0), 0.0, 1e-12);
}

static void safety_mu_is_gap_over_rss_distance_or_lateral_clearance(void **state)
{
    double d;
    (void)state;
    /* RSS, both at 20 m/s: 20*0.75 + 0.5*3.5*0.5625 + 22.625^2/8 - 400/16 */
    d = cormp_rss_distance(&P, 20.0, 20.0);
    NEAR(d, 15.0 + 0.984375 + 22.625 * 22.625 / 8.0 - 25.0, 1e-9);
    NEAR(cormp_rss_distance(&P, 0.0, 30.0), 0.0, 1e-12); /* fast front vehicle: no distance needed */
    NEAR(cormp_mu_safety_pair(&P, d, d, -1.0), 1.0, 1e-12);
    NEAR(cormp_mu_safety_pair(&P, 0.5 * d, d, -1.0), 0.5, 1e-12);
    NEAR(cormp_mu_safety_pair(&P, 0.0, d, -1.0), 0.0, 1e-12);
    NEAR(cormp_mu_safety_pair(&P, 0.0, d, 1.0), 1.0, 1e-12);  /* safe_lat_m clear beside it */
    NEAR(cormp_mu_safety_pair(&P, 0.0, d, 0.25), 0.25, 1e-12);
    NEAR(cormp_mu_safety_pair(&P, 5.0, 0.0, -1.0), 1.0, 1e-12);
}

static void resource_states_follow_the_thresholds(void **state)
{
    (void)state;
    assert_int_equal(cormp_state_of(&P, 0.75), CORMP_S_ACQUIRED);
    assert_int_equal(cormp_state_of(&P, 0.74), CORMP_S_DESIRED);
    assert_int_equal(cormp_state_of(&P, 0.5), CORMP_S_DESIRED);
    assert_int_equal(cormp_state_of(&P, 0.49), CORMP_S_THREATENED);
    assert_int_equal(cormp_state_of(&P, 0.25), CORMP_S_THREATENED);
    assert_int_equal(cormp_state_of(&P, 0.1), CORMP_S_LOSS);
}

static void profit_is_the_weighted_sum_of_the_mus(void **state)
{
    int m, r;
    (void)state;
    road(2, 0);
    add_obj(CORMP_CLASS_CAR, 50.0, 0.0, 12.0, 0.0);
    assert_int_equal(step(), CORMP_OK);
    for (m = 0; m < CORMP_N_MANEUVERS; m++) {
        double v = 0.0;
        if (!out.eval[m].feasible) {
            continue;
        }
        for (r = 0; r < CORMP_N_RESOURCES; r++) {
            v += out.weights[r] * out.eval[m].mu[r];
            assert_int_equal(out.eval[m].state[r], cormp_state_of(&P, out.eval[m].mu[r]));
        }
        NEAR(out.eval[m].value, v, 1e-12);
    }
}

/* ---------------- feasibility rules ---------------- */

static void single_lane_road_lane_changes_rejected_no_lane(void **state)
{
    (void)state;
    road(1, 0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_NO_LANE);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_NO_LANE);
    assert_int_equal(out.maneuver, CORMP_M_KLA); /* free road below the limit */
}

static void merging_lane_that_ends_within_the_maneuver_rejected_no_lane(void **state)
{
    (void)state;
    road(2, 0);
    w.lane[1].x_end_m = 40.0; /* the left lane ends 40 m ahead, the ego lane goes on */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_NO_LANE);
}

/* A lane that ends 60 m ahead (a turning lane the route does not take): at
 * 10 m/s a change into it ends 42 m ahead, inside it, but one more change
 * out of it would not fit before its end: rejected NO_LANE. The same lane
 * ending 150 m ahead, or the route's own lane, may be entered. */
static void lane_change_into_a_lane_that_ends_before_the_ego_could_leave_it_rejected_no_lane(void **state)
{
    (void)state;
    road(2, 0);
    w.ego.speed_mps = 10.0;
    w.lane[1].x_end_m = 60.0;
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_CLL].end_s_m + 2.3 < 60.0); /* the maneuver itself ends inside it */
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_NO_LANE);
    assert_true(out.eval[CORMP_M_KLS].feasible);
    w.lane[1].x_end_m = 150.0;
    assert_int_equal(step(), CORMP_OK);
    assert_true(rej(CORMP_M_CLL) != CORMP_REJ_NO_LANE);
    w.lane[1].x_end_m = 60.0;
    w.route.valid = 1;
    w.route.ap_lane_rel = 1;
    w.route.dist_to_required_m = 50.0;
    assert_int_equal(step(), CORMP_OK);
    assert_true(rej(CORMP_M_CLL) != CORMP_REJ_NO_LANE);
}

static void shoulder_to_the_right_rejected_lane_type(void **state)
{
    (void)state;
    road(2, 1);
    w.lane[0].type = CORMP_LANE_SHOULDER;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_LANE_TYPE);
}

static void restricted_and_bus_lanes_rejected_restricted(void **state)
{
    (void)state;
    road(3, 1);
    w.lane[2].restricted = 1;
    w.lane[0].type = CORMP_LANE_BUS;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_RESTRICTED);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_RESTRICTED);
}

static void solid_double_and_road_edge_lines_rejected_solid_line(void **state)
{
    (void)state;
    road(3, 1);
    w.lane[1].mark_left = CORMP_MARK_SOLID;
    w.lane[1].mark_right = CORMP_MARK_DOUBLE;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_SOLID_LINE);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_SOLID_LINE);
    road(3, 1);
    w.lane[0].mark_left = CORMP_MARK_ROAD_EDGE; /* seen from the other lane's side */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_SOLID_LINE);
    assert_true(out.eval[CORMP_M_CLL].feasible);
}

static void lane_change_right_after_another_rejected_dwell(void **state)
{
    (void)state;
    road(3, 1);
    ctx.has_lateral = 1;
    ctx.last_lateral_us = now_us; /* a change completed 0.1 s before this cycle */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_DWELL);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_DWELL);
    now_us += (int64_t)(P.lc_dwell_s * 1e6);
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_CLL].feasible);
}

static void lane_change_in_progress_holds_and_rejects_the_other_side_committed(void **state)
{
    (void)state;
    road(3, 1);
    add_obj(CORMP_CLASS_STATIC, 120.0, 0.0, 0.0, 0.0); /* blocks the ego lane */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.maneuver, CORMP_M_CLR); /* keep right: the right lane is free */
    assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING);
    assert_int_equal(out.target_lane_id, 200);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.maneuver, CORMP_M_CLR);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_COMMITTED);
}

/* Open loop: the ego never moves toward the committed lane (a recorded drive
 * replayed, a controller that refuses). The commitment expires after
 * lc_timeout_factor * lc_duration_s without lateral progress, the dwell
 * starts, and the decision after the dwell is a fresh one. */
static void lane_change_the_ego_does_not_follow_expires_after_the_timeout(void **state)
{
    int i, held = 0;
    int64_t t0, timeout_us = (int64_t)(P.lc_timeout_factor * P.lc_duration_s * 1e6);
    (void)state;
    road(3, 1);
    add_obj(CORMP_CLASS_STATIC, 120.0, 0.0, 0.0, 0.0); /* blocks the ego lane */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.maneuver, CORMP_M_CLR);
    assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING);
    t0 = now_us;
    while (now_us - t0 < timeout_us) {
        assert_int_equal(step(), CORMP_OK);
        if (now_us - t0 <= timeout_us) {
            assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING); /* held up to the timeout */
            assert_int_equal(out.maneuver, CORMP_M_CLR);
            held++;
        }
    }
    assert_int_equal(held, 90); /* 9 s of 0.1 s cycles */
    assert_int_equal(ctx.n_lc_expired, 0);
    assert_int_equal(step(), CORMP_OK); /* 9.1 s without progress */
    assert_int_equal(out.lat_mode, CORMP_LAT_KEEP);
    assert_int_equal(ctx.n_lc_expired, 1);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_DWELL);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_DWELL);
    assert_false(out.maneuver == CORMP_M_CLR || out.maneuver == CORMP_M_CLL);
    for (i = 0; i < 19; i++) { /* the dwell: no lateral decision for 2 s */
        assert_int_equal(step(), CORMP_OK);
        assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_DWELL);
        assert_int_equal(out.lat_mode, CORMP_LAT_KEEP);
    }
    now_us += 100000;
    assert_int_equal(step(), CORMP_OK); /* after the dwell: a fresh decision */
    assert_true(out.eval[CORMP_M_CLR].feasible);
    assert_int_equal(out.maneuver, CORMP_M_CLR);
    assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING);
}

/* A change that is being driven, even slowly, is not expired: every 0.25 m
 * of lateral progress toward the target renews the commitment. */
static void lane_change_with_lateral_progress_is_held_past_the_timeout(void **state)
{
    int i;
    int64_t timeout_us = (int64_t)(P.lc_timeout_factor * P.lc_duration_s * 1e6);
    (void)state;
    road(3, 1);
    add_obj(CORMP_CLASS_STATIC, 120.0, 0.0, 0.0, 0.0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.maneuver, CORMP_M_CLR);
    for (i = 1; i <= 140; i++) { /* 14 s, 0.3 m to the right every 4 s */
        if (i % 40 == 0) {
            int l;
            for (l = 0; l < (int)w.n_lane; l++) {
                w.lane[l].c[0] += 0.3; /* the ego moves right: the lanes move left in its frame */
            }
        }
        assert_int_equal(step(), CORMP_OK);
        assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING);
    }
    assert_int_equal(ctx.n_lc_expired, 0);
    /* then no more progress: it expires one timeout after the last one (at 12 s) */
    for (i = 0; i < 200 && out.lat_mode == CORMP_LAT_CHANGING; i++) {
        assert_int_equal(step(), CORMP_OK);
    }
    assert_int_equal(out.lat_mode, CORMP_LAT_KEEP);
    assert_int_equal(ctx.n_lc_expired, 1);
    assert_true(now_us - ctx.lc_progress_us > timeout_us);
    assert_true(now_us - ctx.lc_progress_us <= timeout_us + 100000);
}

static void above_the_limit_holding_speed_rejected_speed_limit(void **state)
{
    (void)state;
    road(1, 0);
    w.ego.speed_mps = 24.0; /* limit 20 */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_SPEED_LIMIT);
    assert_true(out.eval[CORMP_M_KLD].feasible); /* decelerating toward it is allowed */
    assert_true(out.eval[out.maneuver].target_speed_mps < 24.0);
}

static void faster_lane_limit_respected_by_lane_change(void **state)
{
    int k;
    (void)state;
    road(2, 0);
    w.lane[1].speed_limit_mps = 12.0; /* the left lane is slower than the ego */
    assert_int_equal(step(), CORMP_OK);
    /* the change must slow down to 12 m/s before the ego is in that lane */
    for (k = 0; k < ctx.scene.n_samples; k++) {
        const cormp_traj_t *t = &ctx.scene.traj[CORMP_M_CLL];
        if (out.eval[CORMP_M_CLL].feasible && t->lane[k] == 1) {
            assert_true(t->v[k] <= 12.0 + 1e-9);
        }
    }
    if (!out.eval[CORMP_M_CLL].feasible) {
        assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_SPEED_LIMIT);
    }
}

static void red_light_too_close_to_stop_rejects_stop_dynamics(void **state)
{
    cormp_light_t *l;
    (void)state;
    road(1, 0);
    w.ego.speed_mps = 20.0;
    w.n_light = 1;
    l = &w.light[0];
    l->lane_id = 200;
    l->state = CORMP_LIGHT_RED;
    l->stop_line_x_m = 15.0; /* needs ~16 m/s^2 */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_STOP), CORMP_REJ_DYNAMICS);
}

static void red_and_unknown_lights_rejected_red_light_stop_stays(void **state)
{
    int s;
    (void)state;
    for (s = 0; s < 2; s++) {
        road(1, 0);
        w.n_light = 1;
        w.light[0].lane_id = 200;
        w.light[0].state = s == 0 ? CORMP_LIGHT_RED : CORMP_LIGHT_UNKNOWN;
        w.light[0].stop_line_x_m = 40.0;
        assert_int_equal(step(), CORMP_OK);
        assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_RED_LIGHT);
        assert_int_equal(rej(CORMP_M_KLA), CORMP_REJ_RED_LIGHT);
        assert_true(out.eval[CORMP_M_STOP].feasible);
        assert_int_equal(out.maneuver, CORMP_M_STOP);
        assert_true(out.eval[CORMP_M_STOP].end_s_m + 2.3 <= 40.0);
    }
    /* a light of another lane does not concern the ego */
    road(2, 0);
    w.n_light = 1;
    w.light[0].lane_id = 201;
    w.light[0].state = CORMP_LIGHT_RED;
    w.light[0].stop_line_x_m = 40.0;
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLS].feasible);
    /* nor a line already behind the front bumper */
    road(1, 0);
    w.n_light = 1;
    w.light[0].lane_id = 200;
    w.light[0].state = CORMP_LIGHT_RED;
    w.light[0].stop_line_x_m = 1.0;
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLS].feasible);
}

static void amber_with_comfortable_stop_rejected_amber_but_too_close_may_cross(void **state)
{
    (void)state;
    road(1, 0);
    w.n_light = 1;
    w.light[0].lane_id = 200;
    w.light[0].state = CORMP_LIGHT_AMBER;
    w.light[0].stop_line_x_m = 50.0; /* 15 m/s: stopping needs 2.4 m/s^2 <= 3 */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_AMBER_LIGHT);
    w.light[0].stop_line_x_m = 15.0; /* stopping needs 8.9 m/s^2: go through */
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLS].feasible);
}

static void pedestrian_on_crosswalk_rejects_crossing_crosswalk(void **state)
{
    (void)state;
    road(1, 0);
    w.n_crosswalk = 1;
    w.crosswalk[0].x_near_m = 45.0;
    w.crosswalk[0].x_far_m = 49.0;
    w.crosswalk[0].y_right_m = -5.0;
    w.crosswalk[0].y_left_m = 5.0;
    add_obj(CORMP_CLASS_PEDESTRIAN, 47.0, 3.0, 0.0, -1.0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_CROSSWALK);
    assert_int_equal(rej(CORMP_M_KLA), CORMP_REJ_CROSSWALK);
    assert_true(out.eval[CORMP_M_STOP].feasible);
    assert_true(out.eval[CORMP_M_STOP].end_s_m + 2.3 <= 45.0);
    /* pedestrian waiting 4 m beside it, walking away: the crosswalk is free */
    w.obj[0].y_m = 9.0;
    w.obj[0].vy_mps = 1.0;
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLS].feasible);
}

/* A pedestrian standing still on the kerb, just beyond the crossing's edge
 * (waiting for its own signal): the crossing is free and the ego may cross;
 * the same pedestrian walking off the kerb onto it, or standing on it,
 * occupies it and the ego stops before it. */
static void pedestrian_waiting_on_the_kerb_leaves_the_crosswalk_free_walking_off_it_occupies_it(void **state)
{
    (void)state;
    road(1, 0);
    w.ego.speed_mps = 8.0;
    w.n_crosswalk = 1;
    w.crosswalk[0].x_near_m = 30.0;
    w.crosswalk[0].x_far_m = 34.0;
    w.crosswalk[0].y_right_m = -5.0;
    w.crosswalk[0].y_left_m = 5.0;
    add_obj(CORMP_CLASS_PEDESTRIAN, 32.0, 5.3, 0.0, 0.0); /* 0.3 m beyond the left edge, standing */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(ctx.scene.cw_occupied[0], 0);
    assert_true(out.eval[CORMP_M_KLA].feasible);
    assert_true(out.eval[CORMP_M_KLS].feasible);
    assert_int_equal(out.fallback, CORMP_FB_NONE);
    /* it steps off the kerb toward the road at walking pace */
    w.obj[0].vy_mps = -1.2;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(ctx.scene.cw_occupied[0], 1);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_CROSSWALK);
    assert_true(out.maneuver == CORMP_M_STOP || out.maneuver == CORMP_M_KLD); /* slows, short of it */
    assert_true(out.eval[out.maneuver].end_s_m + 2.3 <= 30.0);
    assert_true(out.eval[CORMP_M_STOP].end_s_m + 2.3 <= 30.0);
    /* standing still again, but on the crossing */
    w.obj[0].vy_mps = 0.0;
    w.obj[0].y_m = 4.7;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(ctx.scene.cw_occupied[0], 1);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_CROSSWALK);
}

/* The ego standing (inside a junction, say) and a car crossing in front of
 * it, 0.3 m from its front bumper: moving off would hit it, and standing
 * still is all the ego can do about a car moving into it. STOP stays
 * feasible and is the normal decision, not the emergency fallback; the
 * rolling ego's STOP (it travels) is rejected as before. */
static void standing_ego_with_a_car_moving_into_it_keeps_stop_feasible_not_the_fallback(void **state)
{
    cormp_object_t *o;
    (void)state;
    road(1, 0);
    w.ego.speed_mps = 0.0;
    o = add_obj(CORMP_CLASS_CAR, 2.3 + 0.3 + 0.95, -5.0, 0.0, 2.0); /* crossing from the right */
    o->heading_rad = 1.5707963267948966;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_KLA), CORMP_REJ_COLLISION);
    assert_true(out.eval[CORMP_M_STOP].feasible);
    assert_int_equal(out.fallback, CORMP_FB_NONE);
    assert_true(out.maneuver == CORMP_M_STOP || out.maneuver == CORMP_M_KLS || out.maneuver == CORMP_M_KLD);
    NEAR(out.eval[out.maneuver].end_s_m, 0.0, 1e-9);
    assert_int_equal(out.eval[CORMP_M_STOP].state[CORMP_R_SAFETY], CORMP_S_LOSS); /* recorded */
    /* the same car with the ego rolling at 3 m/s: STOP travels and is judged as always */
    assert_int_equal(cormp_init(&ctx, &P), CORMP_OK);
    w.ego.speed_mps = 3.0;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_STOP), CORMP_REJ_COLLISION);
    assert_int_equal(out.fallback, CORMP_FB_NONE_FEASIBLE);
}

/* A car stopped across the ego's path just short of it (turned 72 degrees,
 * its box 0.15 m clear of the ego's side, beside the ego's front): the
 * collision rule lets the standing ego pass with half of that clearance, and
 * the lead-following law must agree, or it holds the ego behind it at a
 * negative gap (KLA no faster than KLS, for ever). */
static void car_stopped_across_the_path_just_short_of_the_ego_does_not_hold_it(void **state)
{
    cormp_object_t *o;
    double hy;
    (void)state;
    road(1, 0);
    w.ego.speed_mps = 0.0;
    w.ego.length_m = 5.0;
    w.ego.width_m = 1.8;
    o = add_obj(CORMP_CLASS_CAR, 3.08, 0.0, 0.0, 0.0);
    o->length_m = 5.0;
    o->width_m = 1.8;
    o->heading_rad = 1.25;
    hy = 2.5 * sin(1.25) + 0.9 * cos(1.25);
    o->y_m = -(hy + 0.9 + 0.15);
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLA].feasible);
    assert_int_equal(out.maneuver, CORMP_M_KLA);
    assert_true(out.accel_cmd_mps2 > 0.0);
    assert_true(out.eval[CORMP_M_KLA].target_speed_mps > 2.0);
    /* 0.15 m into the ego's path instead: it is in the way, the ego stays */
    o->y_m = -(hy + 0.9 - 0.15);
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLA].reject == CORMP_REJ_COLLISION || out.eval[CORMP_M_KLA].target_speed_mps < 0.1);
    assert_true(out.accel_cmd_mps2 <= 0.0);
}

static void car_beside_the_ego_rejects_lane_change_collision(void **state)
{
    (void)state;
    road(2, 0);
    add_obj(CORMP_CLASS_CAR, 2.0, 3.5, 15.0, 0.0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_COLLISION);
    assert_true(out.eval[CORMP_M_KLS].feasible);
}

static void fast_car_closing_in_target_lane_rejects_lane_change_ttc(void **state)
{
    (void)state;
    road(2, 0);
    /* 55 m behind in the left lane, 12 m/s faster: the ego would enter its
     * path with less than 2 s to collision (but no overlap within 4 s) */
    add_obj(CORMP_CLASS_CAR, -55.0, 3.5, 27.0, 0.0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_TTC);
    assert_true(out.eval[CORMP_M_CLL].ttc_min_s < P.ttc_min_s);
}

static void nothing_feasible_gives_the_flagged_emergency_fallback(void **state)
{
    (void)state;
    road(1, 0);
    w.ego.speed_mps = 20.0;
    add_obj(CORMP_CLASS_STATIC, 12.0, 0.0, 0.0, 0.0); /* 7 m gap at 20 m/s */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.fallback, CORMP_FB_NONE_FEASIBLE);
    assert_int_equal(out.maneuver, CORMP_M_STOP);
    NEAR(out.accel_cmd_mps2, P.a_min_mps2, 1e-12);
    assert_int_equal(out.runner_up, -1);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_COLLISION);
}

/* Index of the prediction of world object src, -1 if it was not selected. */
static int pred_of(int src)
{
    int i;
    for (i = 0; i < (int)ctx.scene.n_pred; i++) {
        if ((int)ctx.scene.pred[i].src == src) {
            return i;
        }
    }
    return -1;
}

static double pred_end_y(int src)
{
    int i = pred_of(src);
    assert_true(i >= 0);
    return ctx.scene.pred[i].y[ctx.scene.n_samples - 1];
}

static double pred_end_x(int src)
{
    int i = pred_of(src);
    assert_true(i >= 0);
    return ctx.scene.pred[i].x[ctx.scene.n_samples - 1];
}

/* The ego's heading 0.05 rad off its lane (real headings are that noisy):
 * in the ego frame every lane slopes by 0.05 and a car that follows the
 * right lane has a ground vy of +0.75 m/s, toward the ego lane. It is a car
 * following its lane, not a cut-in: predicted along its lane, not into the
 * ego's. */
static void object_following_a_sloped_lane_is_predicted_along_it(void **state)
{
    int l;
    double yend;
    (void)state;
    road(2, 1);
    for (l = 0; l < 2; l++) {
        w.lane[l].c[1] = 0.05;
    }
    add_obj(CORMP_CLASS_CAR, 10.0, -3.5 + 0.05 * 10.0, 15.0, 0.75);
    assert_int_equal(step(), CORMP_OK);
    yend = pred_end_y(0);
    NEAR(yend, cormp_lane_y(&w.lane[0], pred_end_x(0)), 0.01); /* still on the right lane's centre */
    assert_true(out.eval[CORMP_M_KLS].feasible);
    assert_int_equal(out.fallback, CORMP_FB_NONE);
}

/* A car 1 m off its lane centre moving back toward it (the end of its own
 * lane change) is predicted to its centre, not held on the lane line. A car
 * moving toward the ego lane at 1 m/s is still predicted into it (cut-in);
 * 0.4 m/s sideways is within heading noise and predicted along its lane. */
static void lateral_moves_relative_to_the_lane_are_predicted_by_their_direction(void **state)
{
    (void)state;
    road(2, 0);
    add_obj(CORMP_CLASS_CAR, 30.0, 2.5, 15.0, 0.8); /* left lane, 1 m right of its centre, moving left */
    assert_int_equal(step(), CORMP_OK);
    NEAR(pred_end_y(0), 3.5, 0.01);

    road(2, 0);
    add_obj(CORMP_CLASS_CAR, 30.0, 3.5, 15.0, -1.0); /* cut-in from the left lane */
    assert_int_equal(step(), CORMP_OK);
    NEAR(pred_end_y(0), 0.0, 0.01);

    road(2, 0);
    add_obj(CORMP_CLASS_CAR, 30.0, 3.5, 15.0, -0.4); /* below CORMP_LAT_TURN_MPS */
    assert_int_equal(step(), CORMP_OK);
    NEAR(pred_end_y(0), 3.5, 0.01);
}

/* The last half metre of a lane change from lane +2 into lane +1 (lateral
 * speed still 1.3 m/s, 0.45 m from lane +1's centre, moving toward it; a
 * highway-env car ends its changes like this): it settles on lane +1's centre
 * and is no cut-in into the ego lane, which keeping the lane beside it at the
 * same speed shows. It was predicted on into the ego lane, KLS's safety went
 * down and the ego moved away right, then came back. */
static void lane_change_ending_near_the_centre_is_not_predicted_into_the_next_lane(void **state)
{
    (void)state;
    road(3, 0);
    w.ego.speed_mps = 20.0;
    add_obj(CORMP_CLASS_CAR, 25.0, 3.5 + 0.45, 20.0, -1.3);
    assert_int_equal(step(), CORMP_OK);
    NEAR(pred_end_y(0), 3.5, 0.01);
    assert_true(out.eval[CORMP_M_KLS].feasible);
    assert_true(out.eval[CORMP_M_KLS].mu[CORMP_R_SAFETY] > 0.99);
    assert_int_equal(out.maneuver, CORMP_M_KLS);
}

/* Half way through a lane change to the right, executed with 0.18 rad of
 * heading (highway-env's controller): 1.8 m right of the ego lane's centre,
 * the lanes slope by tan(0.18) in the ego frame. A car 18 m ahead in the ego
 * lane (the origin), 6 m/s slower, is passed in the target lane one lane
 * apart: finishing the change is feasible. In ego axes the two footprints
 * (the car's box widened by its heading) overlapped in y where the ego went
 * by it, 3.3 m apart along y but 4 m across the lanes, and the change was
 * rejected COLLISION and aborted. A car beside the ego's place in the target
 * lane is still a collision. */
static void lane_change_under_way_with_a_large_heading_passes_a_car_in_the_origin_lane(void **state)
{
    const double hd = 0.18, sl = tan(0.18);
    int l, pass;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        cormp_object_t *o;
        double yl, x0, vo;
        road(2, 1);
        w.ego.speed_mps = 25.0;
        w.ego.heading_rad = -hd;
        w.ego.length_m = 5.0;
        w.ego.width_m = 2.0;
        for (l = 0; l < 2; l++) {
            w.lane[l].width_m = 4.0;
            w.lane[l].c[0] = 1.8 - 4.0 * (double)(1 - l);
            w.lane[l].c[1] = sl;
            w.lane[l].speed_limit_mps = 30.0;
        }
        /* the car 18 m ahead in the origin lane; then 2 m ahead in the
         * target lane at the ego's speed */
        x0 = pass == 0 ? 18.0 : 2.0;
        yl = pass == 0 ? 1.8 : -2.2;
        vo = pass == 0 ? 18.5 : 25.0;
        o = add_obj(CORMP_CLASS_CAR, x0, yl + sl * x0, vo * cos(hd), vo * sin(hd));
        o->heading_rad = hd;
        o->length_m = 5.0;
        o->width_m = 2.0;
        assert_int_equal(cormp_init(&ctx, &P), CORMP_OK);
        assert_int_equal(step(), CORMP_OK);
        if (pass == 0) {
            assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_NONE);
            assert_true(out.eval[CORMP_M_CLR].mu[CORMP_R_SAFETY] > 0.5);
        } else {
            assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_COLLISION);
        }
    }
}

/* A car ending its lane change into lane +2, 0.84 m short of that lane's
 * centre and moving toward it at 2.4 m/s across the lane, is predicted the
 * same relative to its lanes whether they run along the ego frame's x or
 * slope by 0.2 in it (the ego's heading off its lane during its own change,
 * as in highway-env): 2 s ahead it is within 0.1 m of the same offset from
 * lane +2's centre. With the end tangent flat in ego axes the sloped case
 * was 1.2 m from that centre, toward the lane the ego was changing into. */
static void lane_change_prediction_does_not_depend_on_the_ego_frame_rotation(void **state)
{
    double rel[2];
    int pass;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        const double sl = pass == 0 ? 0.0 : -0.2;
        int l, i, k;
        double x0 = 2.4, yc2;
        road(3, 0);
        w.ego.speed_mps = 21.5;
        w.ego.heading_rad = -atan(sl);
        for (l = 0; l < 3; l++) {
            w.lane[l].width_m = 4.0;
            w.lane[l].c[0] = 4.0 * (double)l;
            w.lane[l].c[1] = sl;
            w.lane[l].speed_limit_mps = 30.0;
        }
        yc2 = 8.0 + sl * x0;
        add_obj(CORMP_CLASS_CAR, x0, yc2 - 0.84, 20.3, 20.3 * sl + 2.4);
        assert_int_equal(cormp_init(&ctx, &P), CORMP_OK);
        assert_int_equal(step(), CORMP_OK);
        i = pred_of(0);
        assert_true(i >= 0);
        k = (ctx.scene.n_samples - 1) / 2;
        rel[pass] = ctx.scene.pred[i].y[k] - cormp_lane_y(&w.lane[2], ctx.scene.pred[i].x[k]);
    }
    assert_true(rel[0] > -0.84 && rel[0] <= 0.0); /* on its way to the centre */
    NEAR(rel[1], rel[0], 0.1);
}

/* A change to the right under way at 16 m/s with 0.27 rad of heading
 * (highway-env's controller), 1.9 m right of the origin lane's centre: the
 * lanes slope by tan(0.27) in the ego frame, which is no sideways move, and
 * finishing the change is not rejected DYNAMICS (the slope in ego axes was
 * taken for the change's, 0.48 against CORMP_LC_SLOPE_MAX 0.3, and the
 * change aborted). A change from standstill that covers 5 m in its 6 s is
 * still too steep. */
static void lane_change_under_way_is_judged_steep_across_the_lanes_not_in_ego_axes(void **state)
{
    const double sl = tan(0.27);
    int l;
    (void)state;
    road(2, 1);
    w.ego.speed_mps = 16.0;
    w.ego.heading_rad = -0.27;
    for (l = 0; l < 2; l++) {
        w.lane[l].width_m = 4.0;
        w.lane[l].c[0] = 1.9 - 4.0 * (double)(1 - l);
        w.lane[l].c[1] = sl;
        w.lane[l].speed_limit_mps = 30.0;
    }
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_NONE);

    road(2, 1);
    w.ego.speed_mps = 0.0;
    P.accel_mps2 = 0.3;
    assert_int_equal(cormp_init(&ctx, &P), CORMP_OK);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_CLR), CORMP_REJ_DYNAMICS);
}

/* Dense traffic with wide vehicles in narrow lanes (NGSIM US-101: 3.1-3.5 m
 * lanes, 2.3-2.4 m wide vehicles): a car passing in the adjacent lane,
 * 0.75 m clear of the ego's footprint, is no collision for keeping the lane
 * (the lateral growth of the margin is capped at growth_lat_max_m; with the
 * full growth the margin reached 0.85 m alongside and every keep-lane
 * maneuver was rejected). */
static void car_passing_in_a_narrow_adjacent_lane_does_not_block_keeping_the_lane(void **state)
{
    cormp_object_t *o;
    int l;
    (void)state;
    road(2, 0);
    for (l = 0; l < 2; l++) {
        w.lane[l].width_m = 3.1;
        w.lane[l].c[0] = 3.1 * (double)l;
    }
    w.ego.width_m = 2.4;
    o = add_obj(CORMP_CLASS_CAR, -12.0, 3.1, 17.0, 0.0);
    o->width_m = 2.3;
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLS].feasible);
    assert_true(out.eval[CORMP_M_KLA].feasible);
    assert_int_equal(out.fallback, CORMP_FB_NONE);
    /* with the full lateral growth (the old behaviour) it is rejected */
    P.growth_lat_max_m = 5.0;
    assert_int_equal(cormp_init(&ctx, &P), CORMP_OK);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_COLLISION);
}

/* Side by side now, 0.4 m clear (less than the collision margin): no maneuver
 * can change the present, keeping the lane is feasible; moving toward it is not. */
static void car_side_by_side_closer_than_the_margin_leaves_keeping_the_lane(void **state)
{
    cormp_object_t *o;
    (void)state;
    road(2, 0);
    w.ego.width_m = 2.4;
    o = add_obj(CORMP_CLASS_CAR, 0.5, 2.75, 15.0, 0.0); /* 2.75 - 1.15 - 1.2 = 0.4 m clear */
    o->width_m = 2.3;
    assert_int_equal(step(), CORMP_OK);
    assert_true(out.eval[CORMP_M_KLS].feasible);
    assert_int_equal(rej(CORMP_M_CLL), CORMP_REJ_COLLISION);
    assert_int_equal(out.fallback, CORMP_FB_NONE);
}

/* Nothing feasible, the threat beside and cutting in (not ahead): braking
 * at a_min would not avoid it; the least-bad keep-lane maneuver is driven at
 * its own acceleration, flagged LEAST_BAD. The threat-ahead case keeps
 * the hard STOP (nothing_feasible_gives_the_flagged_emergency_fallback). */
static void nothing_feasible_with_the_threat_beside_drives_the_least_bad_maneuver(void **state)
{
    (void)state;
    road(2, 0);
    add_obj(CORMP_CLASS_CAR, -3.0, 3.5, 16.0, -1.2);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(rej(CORMP_M_KLS), CORMP_REJ_COLLISION);
    assert_int_equal(rej(CORMP_M_STOP), CORMP_REJ_COLLISION);
    assert_int_equal(out.fallback, CORMP_FB_LEAST_BAD);
    assert_int_equal(out.maneuver, CORMP_M_KLS); /* all overlap at the same sample: the preference order */
    NEAR(out.accel_cmd_mps2, out.eval[CORMP_M_KLS].accel_mps2, 1e-12);
    assert_true(out.accel_cmd_mps2 > P.a_min_mps2 + 1.0);
    assert_int_equal(out.target_lane_id, 200);
    assert_string_equal(cormp_fallback_str(CORMP_FB_LEAST_BAD), "least_bad");
    {
        char line[400];
        (void)cormp_explain(&out, line, (int)sizeof line);
        assert_non_null(strstr(line, "KLS fallback (least_bad, status ok)"));
    }
}

static void objects_below_min_exist_prob_are_ignored(void **state)
{
    cormp_object_t *o;
    (void)state;
    road(1, 0);
    o = add_obj(CORMP_CLASS_STATIC, 12.0, 0.0, 0.0, 0.0);
    o->exist_prob = 0.1;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.fallback, CORMP_FB_NONE);
    assert_int_equal(out.n_interacting, 0);
}

static void far_lane_and_far_away_objects_are_not_interacting(void **state)
{
    (void)state;
    road(4, 0);
    add_obj(CORMP_CLASS_CAR, 30.0, 10.5, 15.0, 0.0);  /* lane +3: out of reach */
    add_obj(CORMP_CLASS_CAR, 900.0, 0.0, 15.0, 0.0);  /* beyond the window */
    add_obj(CORMP_CLASS_CAR, -300.0, 0.0, 15.0, 0.0); /* far behind, not closing */
    add_obj(CORMP_CLASS_CAR, 30.0, 3.5, 15.0, 0.0);   /* lane +1: interacting */
    add_obj(CORMP_CLASS_CAR, -40.0, 0.0, 25.0, 0.0);  /* behind, closing fast */
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.n_interacting, 2);
}

static void keep_right_a_priori_lane_is_the_rightmost_free_lane_or_the_route(void **state)
{
    (void)state;
    road(3, 2);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.ap_lane_rel, -2);
    /* a stopped car blocks the rightmost lane: the middle one becomes L_ap */
    add_obj(CORMP_CLASS_STATIC, 80.0, -7.0, 0.0, 0.0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.ap_lane_rel, -1);
    /* a route wins over the policy */
    w.route.valid = 1;
    w.route.ap_lane_rel = 0;
    w.route.dist_to_required_m = 1000.0;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.ap_lane_rel, 0);
}

static void route_needing_the_left_lane_soon_pulls_twice_as_hard_and_cormp_changes_left(void **state)
{
    (void)state;
    road(2, 0);
    w.route.valid = 1;
    w.route.ap_lane_rel = 1;
    w.route.dist_to_required_m = 5000.0; /* far: normal pull */
    assert_int_equal(step(), CORMP_OK);
    NEAR(out.eval[CORMP_M_KLS].mu[CORMP_R_APRIORI], 0.5, 1e-9);
    w.route.dist_to_required_m = 150.0;  /* within ap_urgent_m: doubled */
    assert_int_equal(step(), CORMP_OK);
    NEAR(out.eval[CORMP_M_KLS].mu[CORMP_R_APRIORI], 0.0, 1e-9);
    NEAR(out.eval[CORMP_M_CLL].mu[CORMP_R_APRIORI], 1.0, 1e-9);
    assert_int_equal(out.maneuver, CORMP_M_CLL);
    assert_int_equal(out.ap_lane_rel, 1);
}

static void explanation_names_the_decision_the_runner_up_and_the_rejections(void **state)
{
    char buf[512];
    int n;
    (void)state;
    road(1, 0);
    w.n_light = 1;
    w.light[0].lane_id = 200;
    w.light[0].state = CORMP_LIGHT_RED;
    w.light[0].stop_line_x_m = 40.0;
    assert_int_equal(step(), CORMP_OK);
    n = cormp_explain(&out, buf, (int)sizeof buf);
    assert_true(n > 0 && n < (int)sizeof buf);
    assert_non_null(strstr(buf, "STOP V="));
    assert_non_null(strstr(buf, "KLS rejected red_light"));
    assert_non_null(strstr(buf, "safety acquired"));
    /* truncation keeps a terminated string */
    n = cormp_explain(&out, buf, 10);
    assert_int_equal((int)strlen(buf), 9);
    assert_int_equal(cormp_explain(&out, NULL, 10), 0);
}

/* ---------------- bad input ---------------- */

static void expect_invalid(cormp_status_t want)
{
    int m;
    assert_int_equal(step(), want);
    assert_int_equal(out.status, want);
    assert_int_equal(out.fallback, CORMP_FB_INVALID_INPUT);
    assert_int_equal(out.maneuver, CORMP_M_STOP);
    NEAR(out.accel_cmd_mps2, P.a_min_mps2, 1e-12);
    for (m = 0; m < CORMP_N_MANEUVERS; m++) {
        assert_int_equal(out.eval[m].reject, CORMP_REJ_INPUT);
        assert_false(out.eval[m].feasible);
    }
    assert_int_equal(cormp_world_validate(&w) == CORMP_OK ? CORMP_ERR_TIME : cormp_world_validate(&w), want);
}

static void nan_and_inf_inputs_rejected_not_finite_with_fallback(void **state)
{
    (void)state;
    road(1, 0);
    w.ego.speed_mps = (double)NAN;
    expect_invalid(CORMP_ERR_NOT_FINITE);
    road(1, 0);
    add_obj(CORMP_CLASS_CAR, (double)INFINITY, 0.0, 0.0, 0.0);
    expect_invalid(CORMP_ERR_NOT_FINITE);
    road(1, 0);
    w.lane[0].c[2] = (double)NAN;
    expect_invalid(CORMP_ERR_NOT_FINITE);
    road(1, 0);
    w.n_light = 1;
    w.light[0].stop_line_x_m = -(double)INFINITY;
    expect_invalid(CORMP_ERR_NOT_FINITE);
}

static void negative_sizes_and_out_of_range_values_rejected_range_with_fallback(void **state)
{
    cormp_object_t *o;
    (void)state;
    road(1, 0);
    w.ego.length_m = -4.0;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.ego.speed_mps = -1.0;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    o = add_obj(CORMP_CLASS_CAR, 20.0, 0.0, 0.0, 0.0);
    o->width_m = 0.0;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    o = add_obj(CORMP_CLASS_CAR, 20.0, 0.0, 0.0, 0.0);
    o->exist_prob = 1.5;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].x_end_m = w.lane[0].x_start_m;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.n_crosswalk = 1;
    w.crosswalk[0].x_near_m = 30.0;
    w.crosswalk[0].x_far_m = 26.0;
    w.crosswalk[0].y_right_m = -3.0;
    w.crosswalk[0].y_left_m = 3.0;
    expect_invalid(CORMP_ERR_RANGE);
}

/* The fuzzers' lanes (fuzz/regress/adapter_road/F5-*): finite values that
 * made the outputs NaN or Inf are refused by the physical bounds. */
static void lanes_outside_physical_bounds_rejected_range_with_fallback(void **state)
{
    (void)state;
    road(1, 0);
    w.lane[0].width_m = 1.8e-307;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].width_m = 0.99;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].speed_limit_mps = 1.85e-307;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].c[3] = -5.5e303;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].c[3] = 0.011;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].c[2] = -0.051;
    expect_invalid(CORMP_ERR_RANGE);
    road(1, 0);
    w.lane[0].c[1] = 1.01;
    expect_invalid(CORMP_ERR_RANGE);
    road(2, 0);
    w.lane[1].speed_limit_mps = 0.5; /* any lane, not only the ego's */
    expect_invalid(CORMP_ERR_RANGE);
    /* the bounds themselves are accepted and planned on with finite outputs */
    road(1, 0);
    w.lane[0].width_m = 1.0;
    w.lane[0].speed_limit_mps = 1.0;
    w.lane[0].c[1] = 1.0;
    w.lane[0].c[2] = 0.05;
    w.lane[0].c[3] = -0.01;
    w.ego.speed_mps = 1.0;
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.status, CORMP_OK);
    assert_true(isfinite(out.margin));
    {
        int m, k;
        for (m = 0; m < CORMP_N_MANEUVERS; m++) {
            assert_true(isfinite(out.eval[m].value));
            for (k = 0; k < CORMP_BEZIER_POINTS; k++) {
                assert_true(isfinite(out.eval[m].ctrl_x_m[k]) && isfinite(out.eval[m].ctrl_y_m[k]));
            }
        }
    }
}

/* Behind validation: a maneuver with any number that is not finite is made
 * infeasible (NUMERIC) and its published figures are zeroed, so the decision
 * never picks it and nothing non-finite is published. */
static void a_maneuver_with_a_non_finite_number_is_rejected_numeric(void **state)
{
    cormp_eval_t e;
    int k, m;
    (void)state;
    road(2, 0);
    add_obj(CORMP_CLASS_CAR, 60.0, 0.0, 10.0, 0.0);
    assert_int_equal(step(), CORMP_OK);
    assert_int_equal(out.eval[CORMP_M_KLD].reject, CORMP_REJ_NONE);
    e = out.eval[CORMP_M_KLD];
    cormp_guard_numeric(&ctx.scene, CORMP_M_KLD, &e); /* all finite: untouched */
    assert_memory_equal(&e, &out.eval[CORMP_M_KLD], sizeof e);

    e.ctrl_y_m[2] = (double)NAN;
    cormp_guard_numeric(&ctx.scene, CORMP_M_KLD, &e);
    assert_int_equal(e.reject, CORMP_REJ_NUMERIC);
    assert_false(e.feasible);
    NEAR(e.value, 0.0, 0.0);
    for (k = 0; k < CORMP_BEZIER_POINTS; k++) {
        NEAR(e.ctrl_y_m[k], 0.0, 0.0);
    }
    e = out.eval[CORMP_M_KLA];
    e.value = (double)INFINITY;
    cormp_guard_numeric(&ctx.scene, CORMP_M_KLA, &e);
    assert_int_equal(e.reject, CORMP_REJ_NUMERIC);
    e = out.eval[CORMP_M_KLS];
    e.mu[CORMP_R_ENERGY] = (double)NAN;
    cormp_guard_numeric(&ctx.scene, CORMP_M_KLS, &e);
    assert_int_equal(e.reject, CORMP_REJ_NUMERIC);
    assert_int_equal(e.state[CORMP_R_SAFETY], CORMP_S_LOSS);
    /* a sample of the trajectory */
    e = out.eval[CORMP_M_STOP];
    ctx.scene.traj[CORMP_M_STOP].v[5] = (double)NAN;
    cormp_guard_numeric(&ctx.scene, CORMP_M_STOP, &e);
    assert_int_equal(e.reject, CORMP_REJ_NUMERIC);
    for (m = 0; m < CORMP_N_MANEUVERS; m++) {
        assert_true(isfinite(out.eval[m].value));
    }
    assert_string_equal(cormp_reject_str(CORMP_REJ_NUMERIC), "numeric");
    assert_string_equal(cormp_reject_str(CORMP_REJ_CUT_IN), "cut_in");
}

static void counts_over_capacity_rejected_capacity_with_fallback(void **state)
{
    (void)state;
    road(1, 0);
    w.n_obj = CORMP_MAX_OBJECTS + 1;
    expect_invalid(CORMP_ERR_CAPACITY);
    road(1, 0);
    w.n_lane = CORMP_MAX_LANES + 1;
    expect_invalid(CORMP_ERR_CAPACITY);
    road(1, 0);
    w.n_light = 60000;
    expect_invalid(CORMP_ERR_CAPACITY);
}

static void enums_out_of_range_rejected_enum_with_fallback(void **state)
{
    (void)state;
    road(1, 0);
    add_obj(CORMP_CLASS_COUNT, 20.0, 0.0, 0.0, 0.0);
    expect_invalid(CORMP_ERR_ENUM);
    road(1, 0);
    w.lane[0].mark_left = 200;
    expect_invalid(CORMP_ERR_ENUM);
    road(1, 0);
    w.lane[0].type = CORMP_LANE_TYPE_COUNT;
    expect_invalid(CORMP_ERR_ENUM);
    road(1, 0);
    w.n_light = 1;
    w.light[0].state = 7;
    expect_invalid(CORMP_ERR_ENUM);
}

static void duplicate_ids_rejected_duplicate_with_fallback(void **state)
{
    (void)state;
    road(1, 0);
    add_obj(CORMP_CLASS_CAR, 20.0, 0.0, 0.0, 0.0);
    add_obj(CORMP_CLASS_CAR, 40.0, 0.0, 0.0, 0.0);
    w.obj[1].id = w.obj[0].id;
    expect_invalid(CORMP_ERR_DUPLICATE);
    road(2, 0);
    w.lane[1].id = w.lane[0].id;
    expect_invalid(CORMP_ERR_DUPLICATE);
    road(2, 0);
    w.lane[1].rel_index = 0;
    expect_invalid(CORMP_ERR_DUPLICATE);
}

static void road_without_ego_lane_rejected_no_ego_lane_with_fallback(void **state)
{
    (void)state;
    road(2, 0);
    w.lane[0].rel_index = -1;
    w.lane[1].rel_index = 1;
    expect_invalid(CORMP_ERR_NO_EGO_LANE);
    road(1, 0);
    w.n_lane = 0;
    expect_invalid(CORMP_ERR_NO_EGO_LANE);
}

static void time_going_backwards_or_standing_still_rejected_time_with_fallback(void **state)
{
    (void)state;
    road(1, 0);
    assert_int_equal(step(), CORMP_OK);
    now_us -= 200000; /* step() adds 100 ms: 100 ms back in time */
    expect_invalid(CORMP_ERR_TIME);
    now_us -= 100000; /* exactly the time of the last valid step */
    expect_invalid(CORMP_ERR_TIME);
    now_us += 100000;
    assert_int_equal(step(), CORMP_OK); /* time moves on: planning resumes */
    assert_int_equal(out.fallback, CORMP_FB_NONE);
}

static void null_arguments_are_refused(void **state)
{
    (void)state;
    assert_int_equal(cormp_step(&ctx, NULL, 5, &out), CORMP_ERR_NULL);
    assert_int_equal(out.fallback, CORMP_FB_INVALID_INPUT);
    assert_int_equal(cormp_step(NULL, &w, 6, &out), CORMP_ERR_NULL);
    assert_int_equal(cormp_step(&ctx, &w, 7, NULL), CORMP_ERR_NULL);
    assert_int_equal(cormp_init(NULL, &P), CORMP_ERR_NULL);
    assert_int_equal(cormp_world_validate(NULL), CORMP_ERR_NULL);
}

static void stale_input_fallback_from_the_daemon_counts_as_a_cycle(void **state)
{
    uint64_t c;
    (void)state;
    road(1, 0);
    assert_int_equal(step(), CORMP_OK);
    c = out.cycle;
    cormp_fallback(&ctx, now_us + 100000, CORMP_FB_STALE_INPUT, &out);
    assert_int_equal(out.cycle, c + 1);
    assert_int_equal(out.fallback, CORMP_FB_STALE_INPUT);
    assert_int_equal(out.status, CORMP_ERR_STALE);
    assert_int_equal(out.maneuver, CORMP_M_STOP);
    NEAR(out.accel_cmd_mps2, P.a_min_mps2, 1e-12);
    assert_int_equal(out.eval[CORMP_M_KLS].reject, CORMP_REJ_INPUT);
}

static void names_are_stable_and_never_null(void **state)
{
    (void)state;
    assert_string_equal(cormp_reject_str(CORMP_REJ_TTC), "ttc");
    assert_string_equal(cormp_reject_str(CORMP_REJ_RED_LIGHT), "red_light");
    assert_string_equal(cormp_reject_str(99), "unknown");
    assert_string_equal(cormp_state_str(CORMP_S_THREATENED), "threatened");
    assert_string_equal(cormp_lat_mode_str(CORMP_LAT_ABORTING), "aborting");
    assert_string_equal(cormp_fallback_str(CORMP_FB_NONE_FEASIBLE), "none_feasible");
    assert_string_equal(cormp_maneuver_str(CORMP_M_CLL), "CLL");
    assert_string_equal(cormp_resource_str(CORMP_R_APRIORI), "APRIORI");
    assert_string_equal(cormp_status_str(CORMP_ERR_NO_EGO_LANE), "no_ego_lane");
    assert_string_equal(cormp_status_str((cormp_status_t)-99), "unknown");
    /* fuzz/regress/outputs/F3-maneuver-status-int32-min: no negation of INT32_MIN */
    assert_string_equal(cormp_status_str((cormp_status_t)INT32_MIN), "unknown");
    assert_string_equal(cormp_status_str((cormp_status_t)(INT32_MIN + 1)), "unknown");
    assert_string_equal(cormp_status_str((cormp_status_t)INT32_MAX), "unknown");
    assert_string_equal(cormp_status_str((cormp_status_t)1), "unknown");
    assert_string_equal(cormp_status_str(CORMP_ERR_DUPLICATE), "duplicate");
    assert_string_equal(cormp_status_str(CORMP_OK), "ok");
}

/* ---- per-element checks: each bound accepted at its public constant,
 * refused just beyond it, and the same verdict from cormp_world_validate ---- */

static cormp_ego_t good_ego(void)
{
    cormp_ego_t e;
    memset(&e, 0, sizeof e);
    e.speed_mps = 15.0;
    e.length_m = 4.6;
    e.width_m = 1.9;
    return e;
}

static void ego_check_accepts_each_bound_and_refuses_just_beyond(void **state)
{
    cormp_ego_t e;
    (void)state;
    e = good_ego();
    assert_int_equal(cormp_ego_check(&e), CORMP_OK);
#define EGO_EDGE(field, at, beyond)                                \
    e = good_ego();                                                \
    e.field = (at);                                                \
    assert_int_equal(cormp_ego_check(&e), CORMP_OK);               \
    e.field = (beyond);                                            \
    assert_int_equal(cormp_ego_check(&e), CORMP_ERR_RANGE);
    EGO_EDGE(speed_mps, CORMP_EGO_SPEED_MAX_MPS, CORMP_EGO_SPEED_MAX_MPS + 0.01)
    EGO_EDGE(speed_mps, 0.0, -0.01)
    EGO_EDGE(length_m, CORMP_EGO_LENGTH_MAX_M, CORMP_EGO_LENGTH_MAX_M + 0.01)
    EGO_EDGE(length_m, 0.01, 0.0)
    EGO_EDGE(width_m, CORMP_EGO_WIDTH_MAX_M, CORMP_EGO_WIDTH_MAX_M + 0.01)
    EGO_EDGE(width_m, 0.01, 0.0)
    EGO_EDGE(accel_mps2, -CORMP_EGO_ACCEL_MAX_MPS2, -CORMP_EGO_ACCEL_MAX_MPS2 - 0.01)
    EGO_EDGE(accel_mps2, CORMP_EGO_ACCEL_MAX_MPS2, CORMP_EGO_ACCEL_MAX_MPS2 + 0.01)
    EGO_EDGE(lat_offset_m, CORMP_EGO_LAT_OFFSET_MAX_M, CORMP_EGO_LAT_OFFSET_MAX_M + 0.01)
    EGO_EDGE(lat_offset_m, -CORMP_EGO_LAT_OFFSET_MAX_M, -CORMP_EGO_LAT_OFFSET_MAX_M - 0.01)
    EGO_EDGE(heading_rad, CORMP_EGO_HEADING_MAX_RAD, CORMP_EGO_HEADING_MAX_RAD + 0.01)
    EGO_EDGE(heading_rad, -CORMP_EGO_HEADING_MAX_RAD, -CORMP_EGO_HEADING_MAX_RAD - 0.01)
#undef EGO_EDGE
    e = good_ego();
    e.yaw_rate_rps = NAN;
    assert_int_equal(cormp_ego_check(&e), CORMP_ERR_NOT_FINITE);
    e = good_ego();
    e.speed_mps = INFINITY;
    assert_int_equal(cormp_ego_check(&e), CORMP_ERR_NOT_FINITE);
    assert_int_equal(cormp_ego_check(NULL), CORMP_ERR_NULL);
    /* the world check uses the same rule */
    road(2, 0);
    w.ego.speed_mps = CORMP_EGO_SPEED_MAX_MPS + 0.01;
    assert_int_equal(cormp_world_validate(&w), CORMP_ERR_RANGE);
    w.ego.speed_mps = CORMP_EGO_SPEED_MAX_MPS;
    assert_int_equal(cormp_world_validate(&w), CORMP_OK);
}

static cormp_object_t good_obj(void)
{
    cormp_object_t o;
    memset(&o, 0, sizeof o);
    o.id = 7;
    o.cls = CORMP_CLASS_CAR;
    o.x_m = 30.0;
    o.vx_mps = 10.0;
    o.length_m = 4.5;
    o.width_m = 1.8;
    o.exist_prob = 1.0;
    o.pos_std_m = 0.2;
    return o;
}

static void object_check_accepts_each_bound_and_refuses_just_beyond(void **state)
{
    cormp_object_t o;
    (void)state;
    o = good_obj();
    assert_int_equal(cormp_object_check(&o), CORMP_OK);
#define OBJ_EDGE(field, at, beyond)                                \
    o = good_obj();                                                \
    o.field = (at);                                                \
    assert_int_equal(cormp_object_check(&o), CORMP_OK);            \
    o.field = (beyond);                                            \
    assert_int_equal(cormp_object_check(&o), CORMP_ERR_RANGE);
    OBJ_EDGE(length_m, CORMP_OBJ_LENGTH_MAX_M, CORMP_OBJ_LENGTH_MAX_M + 0.01)
    OBJ_EDGE(length_m, 0.01, 0.0)
    OBJ_EDGE(width_m, CORMP_OBJ_WIDTH_MAX_M, CORMP_OBJ_WIDTH_MAX_M + 0.01)
    OBJ_EDGE(width_m, 0.01, 0.0)
    OBJ_EDGE(pos_std_m, CORMP_OBJ_POS_STD_MAX_M, CORMP_OBJ_POS_STD_MAX_M + 0.01)
    OBJ_EDGE(pos_std_m, 0.0, -0.01)
    OBJ_EDGE(exist_prob, 0.0, -0.01)
    OBJ_EDGE(exist_prob, 1.0, 1.01)
    OBJ_EDGE(x_m, CORMP_COORD_MAX_M, CORMP_COORD_MAX_M + 1.0)
    OBJ_EDGE(x_m, -CORMP_COORD_MAX_M, -CORMP_COORD_MAX_M - 1.0)
    OBJ_EDGE(y_m, CORMP_COORD_MAX_M, CORMP_COORD_MAX_M + 1.0)
    OBJ_EDGE(vx_mps, CORMP_OBJ_SPEED_MAX_MPS, CORMP_OBJ_SPEED_MAX_MPS + 0.01)
    OBJ_EDGE(vx_mps, -CORMP_OBJ_SPEED_MAX_MPS, -CORMP_OBJ_SPEED_MAX_MPS - 0.01)
    OBJ_EDGE(vy_mps, CORMP_OBJ_SPEED_MAX_MPS, CORMP_OBJ_SPEED_MAX_MPS + 0.01)
#undef OBJ_EDGE
    o = good_obj();
    o.cls = CORMP_CLASS_COUNT;
    assert_int_equal(cormp_object_check(&o), CORMP_ERR_ENUM);
    o = good_obj();
    o.heading_rad = NAN;
    assert_int_equal(cormp_object_check(&o), CORMP_ERR_NOT_FINITE);
    assert_int_equal(cormp_object_check(NULL), CORMP_ERR_NULL);
    road(2, 0);
    w.obj[0] = good_obj();
    w.n_obj = 1;
    assert_int_equal(cormp_world_validate(&w), CORMP_OK);
    w.obj[0].width_m = CORMP_OBJ_WIDTH_MAX_M + 0.01;
    assert_int_equal(cormp_world_validate(&w), CORMP_ERR_RANGE);
}

static void lane_check_accepts_each_bound_and_refuses_just_beyond(void **state)
{
    cormp_lane_t l;
    (void)state;
    road(1, 0);
    assert_int_equal(cormp_lane_check(&w.lane[0]), CORMP_OK);
#define LANE_EDGE(field, at, beyond)                               \
    l = w.lane[0];                                                 \
    l.field = (at);                                                \
    assert_int_equal(cormp_lane_check(&l), CORMP_OK);              \
    l.field = (beyond);                                            \
    assert_int_equal(cormp_lane_check(&l), CORMP_ERR_RANGE);
    LANE_EDGE(width_m, CORMP_LANE_WIDTH_MIN_M, CORMP_LANE_WIDTH_MIN_M - 0.01)
    LANE_EDGE(width_m, CORMP_LANE_WIDTH_MAX_M, CORMP_LANE_WIDTH_MAX_M + 0.01)
    LANE_EDGE(speed_limit_mps, CORMP_SPEED_LIMIT_MIN_MPS, CORMP_SPEED_LIMIT_MIN_MPS - 0.01)
    LANE_EDGE(speed_limit_mps, CORMP_SPEED_LIMIT_MAX_MPS, CORMP_SPEED_LIMIT_MAX_MPS + 0.01)
    LANE_EDGE(c[0], CORMP_LANE_C0_MAX, CORMP_LANE_C0_MAX * 1.001)
    LANE_EDGE(c[1], -CORMP_LANE_C1_MAX, -CORMP_LANE_C1_MAX * 1.001)
    LANE_EDGE(c[2], CORMP_LANE_C2_MAX, CORMP_LANE_C2_MAX * 1.001)
    LANE_EDGE(c[3], -CORMP_LANE_C3_MAX, -CORMP_LANE_C3_MAX * 1.001)
    LANE_EDGE(x_end_m, CORMP_COORD_MAX_M, CORMP_COORD_MAX_M + 1.0)
    LANE_EDGE(x_start_m, -CORMP_COORD_MAX_M, -CORMP_COORD_MAX_M - 1.0)
    LANE_EDGE(x_end_m, w.lane[0].x_start_m + 0.01, w.lane[0].x_start_m)
    LANE_EDGE(rel_index, CORMP_MAX_LANES, CORMP_MAX_LANES + 1)
    LANE_EDGE(rel_index, -CORMP_MAX_LANES, -CORMP_MAX_LANES - 1)
#undef LANE_EDGE
    l = w.lane[0];
    l.mark_left = CORMP_MARK_COUNT;
    assert_int_equal(cormp_lane_check(&l), CORMP_ERR_ENUM);
    l = w.lane[0];
    l.type = CORMP_LANE_TYPE_COUNT;
    assert_int_equal(cormp_lane_check(&l), CORMP_ERR_ENUM);
    l = w.lane[0];
    l.restricted = 2;
    assert_int_equal(cormp_lane_check(&l), CORMP_ERR_ENUM);
    l = w.lane[0];
    l.c[2] = NAN;
    assert_int_equal(cormp_lane_check(&l), CORMP_ERR_NOT_FINITE);
    assert_int_equal(cormp_lane_check(NULL), CORMP_ERR_NULL);
}

static void light_check_accepts_its_bound_and_refuses_beyond_or_bad_state(void **state)
{
    cormp_light_t l;
    (void)state;
    memset(&l, 0, sizeof l);
    l.lane_id = 200;
    l.state = CORMP_LIGHT_RED;
    l.stop_line_x_m = CORMP_COORD_MAX_M;
    assert_int_equal(cormp_light_check(&l), CORMP_OK);
    l.stop_line_x_m = -CORMP_COORD_MAX_M - 1.0;
    assert_int_equal(cormp_light_check(&l), CORMP_ERR_RANGE);
    l.stop_line_x_m = 40.0;
    l.state = CORMP_LIGHT_COUNT;
    assert_int_equal(cormp_light_check(&l), CORMP_ERR_ENUM);
    l.state = CORMP_LIGHT_GREEN;
    l.stop_line_x_m = INFINITY;
    assert_int_equal(cormp_light_check(&l), CORMP_ERR_NOT_FINITE);
    assert_int_equal(cormp_light_check(NULL), CORMP_ERR_NULL);
    road(1, 0);
    l.stop_line_x_m = CORMP_COORD_MAX_M + 1.0;
    w.light[0] = l;
    w.n_light = 1;
    assert_int_equal(cormp_world_validate(&w), CORMP_ERR_RANGE);
}

static void crosswalk_check_wants_ordered_spans_within_the_coordinate_bound(void **state)
{
    cormp_crosswalk_t c = {30.0, 34.0, -5.0, 5.0};
    (void)state;
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_OK);
    c.x_far_m = CORMP_COORD_MAX_M;
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_OK);
    c.x_far_m = CORMP_COORD_MAX_M + 1.0;
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_ERR_RANGE);
    c.x_far_m = 30.0; /* x_near < x_far needed */
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_ERR_RANGE);
    c.x_far_m = 34.0;
    c.y_left_m = -5.0; /* y_right < y_left needed */
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_ERR_RANGE);
    c.y_left_m = 5.0;
    c.y_right_m = -CORMP_COORD_MAX_M - 1.0;
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_ERR_RANGE);
    c.y_right_m = NAN;
    assert_int_equal(cormp_crosswalk_check(&c), CORMP_ERR_NOT_FINITE);
    assert_int_equal(cormp_crosswalk_check(NULL), CORMP_ERR_NULL);
    road(1, 0);
    c.y_right_m = -5.0;
    c.x_near_m = 40.0; /* beyond x_far */
    w.crosswalk[0] = c;
    w.n_crosswalk = 1;
    assert_int_equal(cormp_world_validate(&w), CORMP_ERR_RANGE);
}

int main(void)
{
#define T(f) cmocka_unit_test_setup(f, setup)
    const struct CMUnitTest tests[] = {
        T(roc_weights_for_six_resources_match_the_paper_to_1e4),
        T(roc_weights_follow_a_custom_ranking_and_refuse_a_non_permutation),
        T(profiles_rank_resources_as_in_the_paper_table),
        T(custom_profile_uses_its_own_ranking),
        T(default_parameters_are_valid),
        T(bad_parameters_are_refused_with_the_field_name),
        T(comfort_mu_is_one_at_full_anchor_zero_at_zero_anchor_linear_between),
        T(objective_mu_is_one_at_the_limit_and_zero_standing_still),
        T(apriori_mu_is_one_in_the_lane_zero_at_ap_lanes_zero_widths_and_doubles_when_urgent),
        T(energy_mu_charges_kinetic_energy_gained_beyond_what_the_lane_keeps),
        T(crowdedness_mu_is_one_empty_and_zero_at_crowd_ref),
        T(safety_mu_is_gap_over_rss_distance_or_lateral_clearance),
        T(resource_states_follow_the_thresholds),
        T(profit_is_the_weighted_sum_of_the_mus),
        T(single_lane_road_lane_changes_rejected_no_lane),
        T(merging_lane_that_ends_within_the_maneuver_rejected_no_lane),
        T(lane_change_into_a_lane_that_ends_before_the_ego_could_leave_it_rejected_no_lane),
        T(shoulder_to_the_right_rejected_lane_type),
        T(restricted_and_bus_lanes_rejected_restricted),
        T(solid_double_and_road_edge_lines_rejected_solid_line),
        T(lane_change_right_after_another_rejected_dwell),
        T(lane_change_in_progress_holds_and_rejects_the_other_side_committed),
        T(lane_change_the_ego_does_not_follow_expires_after_the_timeout),
        T(lane_change_with_lateral_progress_is_held_past_the_timeout),
        T(above_the_limit_holding_speed_rejected_speed_limit),
        T(faster_lane_limit_respected_by_lane_change),
        T(red_light_too_close_to_stop_rejects_stop_dynamics),
        T(red_and_unknown_lights_rejected_red_light_stop_stays),
        T(amber_with_comfortable_stop_rejected_amber_but_too_close_may_cross),
        T(pedestrian_on_crosswalk_rejects_crossing_crosswalk),
        T(pedestrian_waiting_on_the_kerb_leaves_the_crosswalk_free_walking_off_it_occupies_it),
        T(standing_ego_with_a_car_moving_into_it_keeps_stop_feasible_not_the_fallback),
        T(car_stopped_across_the_path_just_short_of_the_ego_does_not_hold_it),
        T(car_beside_the_ego_rejects_lane_change_collision),
        T(fast_car_closing_in_target_lane_rejects_lane_change_ttc),
        T(nothing_feasible_gives_the_flagged_emergency_fallback),
        T(object_following_a_sloped_lane_is_predicted_along_it),
        T(lateral_moves_relative_to_the_lane_are_predicted_by_their_direction),
        T(lane_change_ending_near_the_centre_is_not_predicted_into_the_next_lane),
        T(lane_change_prediction_does_not_depend_on_the_ego_frame_rotation),
        T(lane_change_under_way_with_a_large_heading_passes_a_car_in_the_origin_lane),
        T(lane_change_under_way_is_judged_steep_across_the_lanes_not_in_ego_axes),
        T(car_passing_in_a_narrow_adjacent_lane_does_not_block_keeping_the_lane),
        T(car_side_by_side_closer_than_the_margin_leaves_keeping_the_lane),
        T(nothing_feasible_with_the_threat_beside_drives_the_least_bad_maneuver),
        T(objects_below_min_exist_prob_are_ignored),
        T(far_lane_and_far_away_objects_are_not_interacting),
        T(keep_right_a_priori_lane_is_the_rightmost_free_lane_or_the_route),
        T(route_needing_the_left_lane_soon_pulls_twice_as_hard_and_cormp_changes_left),
        T(explanation_names_the_decision_the_runner_up_and_the_rejections),
        T(nan_and_inf_inputs_rejected_not_finite_with_fallback),
        T(negative_sizes_and_out_of_range_values_rejected_range_with_fallback),
        T(lanes_outside_physical_bounds_rejected_range_with_fallback),
        T(a_maneuver_with_a_non_finite_number_is_rejected_numeric),
        T(counts_over_capacity_rejected_capacity_with_fallback),
        T(enums_out_of_range_rejected_enum_with_fallback),
        T(duplicate_ids_rejected_duplicate_with_fallback),
        T(road_without_ego_lane_rejected_no_ego_lane_with_fallback),
        T(time_going_backwards_or_standing_still_rejected_time_with_fallback),
        T(null_arguments_are_refused),
        T(stale_input_fallback_from_the_daemon_counts_as_a_cycle),
        T(names_are_stable_and_never_null),
        T(ego_check_accepts_each_bound_and_refuses_just_beyond),
        T(object_check_accepts_each_bound_and_refuses_just_beyond),
        T(lane_check_accepts_each_bound_and_refuses_just_beyond),
        T(light_check_accepts_its_bound_and_refuses_beyond_or_bad_state),
        T(crosswalk_check_wants_ordered_spans_within_the_coordinate_bound),
    };
#undef T
    if (getenv("CORMP_TEST_FILTER") != NULL) {
        cmocka_set_test_filter(getenv("CORMP_TEST_FILTER"));
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
