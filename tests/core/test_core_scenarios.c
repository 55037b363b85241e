/*
 * The paper's simulated situations and other multi-cycle behaviour, closed
 * loop: a small world stepper (road_sim.c) moves the objects at constant
 * velocity and the ego along the decision of each cycle.
 * Set CORMP_TEST_VERBOSE=1 to print the explanation of every cycle.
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
#include "road_sim.h"

static cormp_ctx_t ctx;
static cormp_ctx_t ctx2;
static sim_t sim;
static cormp_world_t world;
static cormp_output_t out;
static cormp_output_t out2;
static double g_exit_X = -1.0; /* > 0: a route that needs lane 0 (the rightmost) by this X */

static int verbose(void)
{
    const char *v = getenv("CORMP_TEST_VERBOSE");
    return v != NULL && v[0] == '1';
}

static void start(int profile)
{
    cormp_params_t p;
    cormp_params_default(&p);
    p.profile = (uint8_t)profile;
    assert_int_equal(cormp_init(&ctx, &p), CORMP_OK);
}

/* One closed-loop cycle; returns the decision. */
static int cycle(void)
{
    cormp_status_t st;
    sim_to_world(&sim, &world);
    if (g_exit_X > 0.0) {
        world.route.valid = 1;
        world.route.ap_lane_rel = (int8_t)-sim_ego_lane(&sim);
        world.route.dist_to_required_m = fmax(0.0, g_exit_X - sim.X);
    }
    st = cormp_step(&ctx, &world, sim.now_us, &out);
    assert_int_equal(st, CORMP_OK);
    if (verbose()) {
        char buf[600];
        (void)cormp_explain(&out, buf, (int)sizeof buf);
        int m;
        printf("t=%5.1f X=%6.1f Y=%5.2f v=%5.2f | %s\n   V:", (double)sim.now_us * 1e-6, sim.X, sim.Y, sim.v, buf);
        for (m = 0; m < CORMP_N_MANEUVERS; m++) {
            const cormp_eval_t *e = &out.eval[m];
            printf(" %s=%.3f[%.2f %.2f %.2f %.2f %.2f %.2f]", cormp_maneuver_str(m), e->value, e->mu[0], e->mu[1],
                   e->mu[2], e->mu[3], e->mu[4], e->mu[5]);
        }
        printf("\n");
    }
    sim_advance(&sim, &out);
    return out.maneuver;
}

static void add_obj(uint32_t id, uint8_t cls, double X, double Y, double vx, double vy)
{
    sim_obj_t *o = &sim.obj[sim.n_obj++];
    memset(o, 0, sizeof *o);
    o->id = id;
    o->cls = cls;
    o->X = X;
    o->Y = Y;
    o->vx = vx;
    o->vy = vy;
    o->length = cls == CORMP_CLASS_PEDESTRIAN ? 0.6 : 4.6;
    o->width = cls == CORMP_CLASS_PEDESTRIAN ? 0.6 : 1.9;
}

/* Paper, Fig. 4 top left: a static object in the middle of the right lane of
 * a two-lane road. */
static void static_obstacle_in_right_lane_cormp_changes_left_passes_and_returns_right(void **state)
{
    int i, changed_left = 0, returned_right = 0, fallbacks = 0;
    double min_clear = 1e9, Y_at_pass = -1.0;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 2, 15.0);
    sim.v = 15.0;
    add_obj(1, CORMP_CLASS_STATIC, 150.0, 0.0, 0.0, 0.0);
    for (i = 0; i < 400; i++) {
        int m = cycle();
        if (m == CORMP_M_CLL && sim.X < 150.0) {
            changed_left = 1;
        }
        if (m == CORMP_M_CLR && sim.X > 150.0 && changed_left) {
            returned_right = 1;
        }
        if (out.fallback != CORMP_FB_NONE) {
            fallbacks++;
        }
        if (Y_at_pass < 0.0 && sim.X >= 150.0) {
            Y_at_pass = sim.Y;
        }
        min_clear = fmin(min_clear, sim_min_clearance(&sim));
    }
    assert_true(changed_left);
    assert_true(Y_at_pass > 0.75 * SIM_LANE_W); /* passed it in the left lane */
    assert_true(returned_right);
    assert_true(fabs(sim.Y) < 0.5);             /* back in the right lane */
    assert_true(sim.X > 150.0 + 200.0);         /* and it kept going */
    assert_true(min_clear > 0.5);
    assert_int_equal(fallbacks, 0);
}

/* Paper, Fig. 4 top right: a red light; the ego stops before the stop line and
 * starts again on green. */
static void red_light_ego_stops_before_the_line_and_starts_on_green(void **state)
{
    int i, stopped = 0, crossed_on_red = 0, crossed_after = 0;
    double front_at_stop = 0.0;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 1, 14.0);
    sim.v = 12.0;
    sim.n_light = 1;
    sim.light[0].X_line = 100.0;
    sim.light[0].lane = 0;
    sim.light[0].state = CORMP_LIGHT_RED;
    for (i = 0; i < 400; i++) {
        double front_before = sim.X + 0.5 * sim.length;
        if (i == 200) {
            sim.light[0].state = CORMP_LIGHT_GREEN; /* t = 20 s */
        }
        (void)cycle();
        assert_int_equal(out.fallback, CORMP_FB_NONE);
        if (sim.light[0].state == CORMP_LIGHT_RED) {
            if (sim.X + 0.5 * sim.length > 100.0) {
                crossed_on_red = 1;
            }
            if (sim.v < 0.05 && !stopped) {
                stopped = 1;
                front_at_stop = sim.X + 0.5 * sim.length;
            }
        } else if (front_before <= 100.0 && sim.X + 0.5 * sim.length > 100.0) {
            crossed_after = 1;
        }
    }
    assert_false(crossed_on_red);
    assert_true(stopped);
    assert_true(front_at_stop <= 100.0);
    assert_true(front_at_stop > 100.0 - 8.0); /* at the line, not far before it */
    assert_true(crossed_after);
    assert_true(sim.v > 10.0);
}

/* Paper, Fig. 4 bottom left: a slower lead vehicle; the ego matches its speed
 * and keeps at least the configured time gap, without collision. */
static void slower_lead_ego_matches_its_speed_and_keeps_the_time_gap(void **state)
{
    int i;
    double min_clear = 1e9, min_tgap = 1e9, vl = 0.0;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 1, 20.0);
    sim.v = 18.0;
    add_obj(7, CORMP_CLASS_CAR, 80.0, 0.0, 10.0, 0.0);
    for (i = 0; i < 600; i++) {
        (void)cycle();
        assert_int_equal(out.fallback, CORMP_FB_NONE);
        min_clear = fmin(min_clear, sim_min_clearance(&sim));
        if (i >= 400) {
            double gap = sim_gap_ahead(&sim, &vl);
            min_tgap = fmin(min_tgap, gap / sim.v);
            assert_true(fabs(sim.v - 10.0) < 0.3);
        }
    }
    assert_true(min_clear > 1.0);
    assert_true(min_tgap >= 1.5);
}

/* Paper, Fig. 4 bottom right: a pedestrian on a crosswalk; the ego stops
 * before it and goes once it is clear. */
static void pedestrian_on_crosswalk_ego_stops_before_it_and_goes_once_clear(void **state)
{
    int i, stopped = 0, entered_while_occupied = 0, passed = 0;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 2, 14.0);
    sim.v = 10.0;
    sim.n_cw = 1;
    sim.cw[0].x_near_m = 60.0;
    sim.cw[0].x_far_m = 64.0;
    sim.cw[0].y_right_m = -1.75;
    sim.cw[0].y_left_m = 5.25;
    add_obj(3, CORMP_CLASS_PEDESTRIAN, 62.0, -1.0, 0.0, 0.5);
    for (i = 0; i < 400; i++) {
        const sim_obj_t *ped = &sim.obj[0];
        int occupied = ped->Y > -1.75 - 1.0 && ped->Y < 5.25 + 1.0;
        (void)cycle();
        assert_int_equal(out.fallback, CORMP_FB_NONE);
        if (occupied && sim.X + 0.5 * sim.length > 60.0 && sim.X - 0.5 * sim.length < 64.0) {
            entered_while_occupied = 1;
        }
        if (occupied && sim.v < 0.05) {
            stopped = 1;
        }
        if (sim.X - 0.5 * sim.length > 64.0) {
            passed = 1;
        }
        assert_true(sim_min_clearance(&sim) > 0.5);
    }
    assert_false(entered_while_occupied);
    assert_true(stopped);
    assert_true(passed);
}

/* A lane change toward a static obstacle's free side becomes unsafe when a
 * fast car comes up in the target lane: cormp aborts back to the origin lane,
 * waits for it to pass, and changes lane afterwards. */
static void lane_change_aborted_when_a_fast_car_comes_up_then_retried(void **state)
{
    int i, aborted = 0, changing_again = 0, injected = 0;
    double min_clear = 1e9, max_Y_after_abort = -1.0;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 2, 20.0);
    sim.v = 15.0;
    add_obj(1, CORMP_CLASS_STATIC, 160.0, 0.0, 0.0, 0.0);
    for (i = 0; i < 300; i++) {
        (void)cycle();
        if (!injected && out.lat_mode == CORMP_LAT_CHANGING && sim.Y > 0.3) {
            add_obj(2, CORMP_CLASS_CAR, sim.X - 35.0, SIM_LANE_W, 30.0, 0.0);
            injected = 1;
        }
        if (injected && out.lat_mode == CORMP_LAT_ABORTING) {
            aborted = 1;
        }
        if (aborted && sim.obj[1].X < sim.X) {
            max_Y_after_abort = fmax(max_Y_after_abort, sim.Y); /* until the fast car is past */
        }
        if (aborted && sim.obj[1].X > sim.X + 10.0 && out.maneuver == CORMP_M_CLL) {
            changing_again = 1;
        }
        min_clear = fmin(min_clear, sim_min_clearance(&sim));
    }
    assert_true(injected);
    assert_true(aborted);
    assert_true(max_Y_after_abort < 0.5 * SIM_LANE_W); /* never crossed into the fast car's lane */
    assert_true(changing_again);
    assert_true(min_clear > 0.5);
}

/* A platform that completes every lane change it has begun (SUMO's lane
 * changes; lc_abortable 0). */
static void start_no_abort(void)
{
    cormp_params_t p;
    cormp_params_default(&p);
    p.lc_abortable = 0.0;
    assert_int_equal(cormp_init(&ctx, &p), CORMP_OK);
}

/* The situation of the abort above on a platform that cannot abort: the
 * change that becomes infeasible is not aborted (an abort that is not
 * executed is no plan to check the other maneuvers against); the change
 * stays the decision until the ego is over the line. */
static void lane_change_the_platform_cannot_abort_is_held_not_aborted(void **state)
{
    int i, injected = 0, infeasible_held = 0, crossed = 0;
    (void)state;
    start_no_abort();
    sim_init(&sim, 2, 20.0);
    sim.v = 15.0;
    add_obj(1, CORMP_CLASS_STATIC, 160.0, 0.0, 0.0, 0.0);
    for (i = 0; i < 300 && !crossed; i++) {
        int m = cycle();
        assert_int_not_equal(out.lat_mode, CORMP_LAT_ABORTING);
        if (!injected && out.lat_mode == CORMP_LAT_CHANGING && sim.Y > 0.3) {
            add_obj(2, CORMP_CLASS_CAR, sim.X - 35.0, SIM_LANE_W, 30.0, 0.0);
            injected = 1;
        } else if (injected) {
            assert_int_equal(m, CORMP_M_CLL);
            assert_int_equal(out.fallback, CORMP_FB_NONE);
            infeasible_held |= !out.eval[CORMP_M_CLL].feasible;
            crossed = sim.Y > 0.5 * SIM_LANE_W;
        } else {
            /* before the change and the injection: nothing to check */
        }
    }
    assert_true(injected);
    assert_true(infeasible_held); /* the fast car made it infeasible: the abort case */
    assert_true(crossed);
}

/* Two lanes, the ego in the left one, which ends 25 m ahead (a turning lane
 * the route does not take), its route needs the right one, and a car in the right lane just behind the ego, 8 m/s faster
 * (SUMO grid, seeds 13 and 32: the car braked to let the ego in, the abort
 * was not executed, the ego ran into its side). Predicted at constant speed
 * the car passes before the ego moves over, and a platform that can abort
 * starts the change at once. One that cannot does not start it while the
 * car is within its RSS distance behind the ego's rear or beside it, and
 * starts it once the car is ahead. */
static void setup_cut_in(void)
{
    sim_init(&sim, 2, 14.0);
    sim.v = 5.0;
    sim.Y = SIM_LANE_W;
    sim.lane_end_X[1] = 25.0;
    add_obj(1, CORMP_CLASS_CAR, -4.4, 0.0, 13.0, 0.0);
    g_exit_X = 25.0;
}

static void lane_change_that_cannot_be_aborted_waits_for_the_car_beside_to_pass(void **state)
{
    int i, started_abortable = -1, rejected_cut_in = 0, started = 0;
    double clear = 1e9;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    setup_cut_in();
    for (i = 0; i < 10 && started_abortable < 0; i++) {
        if (cycle() == CORMP_M_CLR) {
            started_abortable = i;
        }
    }
    assert_true(started_abortable >= 0);
    assert_true(sim.obj[0].X - 0.5 * sim.obj[0].length < sim.X + 0.5 * sim.length); /* the car not yet ahead */

    start_no_abort();
    setup_cut_in();
    for (i = 0; i < 100 && !started; i++) {
        int m = cycle();
        rejected_cut_in |= out.eval[CORMP_M_CLR].reject == CORMP_REJ_CUT_IN;
        if (m == CORMP_M_CLR) {
            started = 1;
            /* the car was wholly ahead of the ego when the change started */
            assert_true(sim.obj[0].X - 0.5 * sim.obj[0].length >= sim.X + 0.5 * sim.length - 1.5);
        }
    }
    for (; i < 200; i++) {
        (void)cycle();
        clear = fmin(clear, sim_min_clearance(&sim));
    }
    g_exit_X = -1.0;
    assert_true(rejected_cut_in);
    assert_true(started);
    assert_true(sim.Y < 0.5 * SIM_LANE_W); /* in the route's lane */
    assert_true(clear > 0.5);
}

/* Two lanes, the route's lane the right one, the left one ending 130 m
 * ahead (a turning lane the route does not take), the ego at 8.75 m/s. A
 * platform that can abort may start a change into it (it aborts if the end
 * comes too close). One that cannot only starts a change into such a lane
 * when the lane goes on past the change's own end, the dwell after it and a
 * change back out (SUMO grid, seed 32: a change started at the margin of the
 * lane rule failed it a cycle later, was held, and the ego stood at the end
 * of the left lane for the rest of the run). */
static void setup_lane_ending(double end_X)
{
    sim_init(&sim, 2, 14.0);
    sim.v = 8.75;
    sim.lane_end_X[1] = end_X;
    g_exit_X = 700.0;
}

static void lane_change_that_cannot_be_aborted_is_not_started_into_a_lane_ending_too_soon(void **state)
{
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    setup_lane_ending(130.0);
    (void)cycle();
    assert_int_equal(out.eval[CORMP_M_CLL].reject, CORMP_REJ_NONE);

    start_no_abort();
    setup_lane_ending(130.0);
    (void)cycle();
    assert_int_equal(out.eval[CORMP_M_CLL].reject, CORMP_REJ_NO_LANE);

    start_no_abort();
    setup_lane_ending(180.0); /* far enough for the change, the dwell and the change back */
    (void)cycle();
    assert_int_equal(out.eval[CORMP_M_CLL].reject, CORMP_REJ_NONE);
    g_exit_X = -1.0;
}

static double bezier_max(const double c[4])
{
    int j;
    double hi = c[0];
    for (j = 1; j <= 100; j++) {
        double u = (double)j / 100.0, m = 1.0 - u;
        hi = fmax(hi, m * m * m * c[0] + 3.0 * m * m * u * c[1] + 3.0 * m * u * u * c[2] + u * u * u * c[3]);
    }
    return hi;
}

/* A vehicle whose own controller changes lanes much faster than planned (a
 * simulator's lateral controller does it in about 1.5 s, cormp plans
 * lc_duration_s): each cycle it moves 0.5 m more than planned, heading
 * 0.21 rad toward the target lane. The re-planned change continues from
 * there without swinging past the target lane's centre (toward whatever is
 * in the lane beyond, which then made the continuation infeasible and the
 * change was aborted: a flip-flop), and it stays the decision. */
static void lane_change_executed_faster_than_planned_is_continued_not_aborted(void **state)
{
    int i, m = -1;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 3, 20.0);
    sim.v = 15.0;
    add_obj(1, CORMP_CLASS_STATIC, 150.0, 0.0, 0.0, 0.0);
    for (i = 0; i < 200 && out.lat_mode != CORMP_LAT_CHANGING; i++) {
        m = cycle();
    }
    assert_int_equal(m, CORMP_M_CLL);
    assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING);
    for (i = 0; i < 2; i++) { /* two more cycles, the vehicle moving fast, still short of the lane line */
        double Y0;
        sim.Y += 0.5;
        sim.heading = 0.21;
        Y0 = sim.Y;
        m = cycle();
        assert_int_equal(m, CORMP_M_CLL);
        assert_int_equal(out.lat_mode, CORMP_LAT_CHANGING);
        assert_int_equal(out.fallback, CORMP_FB_NONE);
        /* the path's lateral excursion (ego frame) ends at the target lane's
         * centre, SIM_LANE_W - Y from the ego, and does not go past it */
        assert_true(bezier_max(out.eval[CORMP_M_CLL].ctrl_y_m) < SIM_LANE_W - Y0 + 0.15);
    }
}

/* An exit three lanes to the right: the route needs the rightmost lane by
 * 900 m ahead. The ego moves over lane by lane, only ever toward it, and is
 * in the exit lane in time. */
static void exit_three_lanes_over_is_reached_lane_by_lane(void **state)
{
    int i, changes = 0, fallbacks = 0, prev;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 4, 25.0);
    sim.v = 25.0;
    sim.Y = 3.0 * SIM_LANE_W;
    g_exit_X = 900.0;
    prev = sim_ego_lane(&sim);
    for (i = 0; i < 400 && sim.X < g_exit_X; i++) {
        (void)cycle();
        if (sim_ego_lane(&sim) != prev) {
            assert_int_equal(sim_ego_lane(&sim), prev - 1); /* only ever toward the exit */
            prev = sim_ego_lane(&sim);
            changes++;
        }
        if (out.fallback != CORMP_FB_NONE) {
            fallbacks++;
        }
    }
    g_exit_X = -1.0;
    assert_int_equal(changes, 3);
    assert_int_equal(sim_ego_lane(&sim), 0);
    assert_true(fabs(sim.Y) < 0.5);
    assert_int_equal(fallbacks, 0);
}

/* A solid line blocks the lane change that a dashed line allows. */
static void solid_line_blocks_the_lane_change_a_dashed_line_allows(void **state)
{
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 2, 15.0);
    sim.v = 15.0;
    add_obj(1, CORMP_CLASS_STATIC, 110.0, 0.0, 0.0, 0.0);
    (void)cycle();
    assert_true(out.eval[CORMP_M_CLL].feasible);
    assert_int_equal(out.maneuver, CORMP_M_CLL);

    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 2, 15.0);
    sim.v = 15.0;
    sim.mark_between[0] = CORMP_MARK_SOLID;
    add_obj(1, CORMP_CLASS_STATIC, 110.0, 0.0, 0.0, 0.0);
    (void)cycle();
    assert_false(out.eval[CORMP_M_CLL].feasible);
    assert_int_equal(out.eval[CORMP_M_CLL].reject, CORMP_REJ_SOLID_LINE);
    assert_int_not_equal(out.maneuver, CORMP_M_CLL);
}

/* Three lanes, mixed traffic, lanes with different limits: the ego never
 * drives above the limit of the lane it is in. */
static void busy_three_lane_road_speed_limit_never_exceeded(void **state)
{
    int i;
    (void)state;
    start(CORMP_PROFILE_AGGRESSIVE);
    sim_init(&sim, 3, 25.0);
    sim.limit_mps[0] = 22.0;
    sim.limit_mps[2] = 30.0;
    sim.v = 20.0;
    add_obj(1, CORMP_CLASS_CAR, 60.0, 0.0, 14.0, 0.0);
    add_obj(2, CORMP_CLASS_TRUCK, 200.0, 0.0, 12.0, 0.0);
    add_obj(3, CORMP_CLASS_CAR, 30.0, 3.5, 19.0, 0.0);
    add_obj(4, CORMP_CLASS_CAR, -40.0, 7.0, 28.0, 0.0);
    add_obj(5, CORMP_CLASS_CAR, 400.0, 3.5, 16.0, 0.0);
    for (i = 0; i < 900; i++) {
        int l;
        (void)cycle();
        l = sim_ego_lane(&sim);
        assert_true(sim.v <= sim.limit_mps[l] + 1e-6);
        assert_true(sim_min_clearance(&sim) > 0.0);
    }
}

/* Closing in at 20 m/s on a lead doing 10 m/s, 100 m ahead on a two-lane
 * road limited to 25 m/s: the Aggressive profile (objective first) overtakes,
 * Regular (safety, comfort, then objective) slows down and follows. */
/* A lead in the right lane of a two-lane road with a 25 m/s limit; returns
 * whether the ego changed left, and whether it was back in the right lane,
 * ahead of the lead, at the end. */
static int run_slow_lead(int profile, double lead_mps, int *returned)
{
    int i, went_left = 0;
    start(profile);
    sim_init(&sim, 2, 25.0);
    sim.v = 20.0;
    add_obj(9, CORMP_CLASS_CAR, 100.0, 0.0, lead_mps, 0.0);
    for (i = 0; i < 300; i++) {
        int m = cycle();
        if (m == CORMP_M_CLL) {
            went_left = 1;
        }
        assert_true(sim_min_clearance(&sim) > 0.5);
        assert_int_equal(out.fallback, CORMP_FB_NONE);
    }
    *returned = went_left && fabs(sim.Y) < 0.5 && sim.X > sim.obj[0].X + 10.0;
    return went_left;
}

/* Keep right except to pass (paper: the Regular driver passes slower
 * vehicles as the human driver did, and returns right): a lead at 10 m/s
 * on a 25 m/s road is passed by Regular and Aggressive alike, one only a
 * little slower (within ap_pass_margin_mps) is followed by Regular. */
static void much_slower_lead_is_passed_slightly_slower_one_followed_by_regular(void **state)
{
    int back = 0;
    (void)state;
    assert_true(run_slow_lead(CORMP_PROFILE_REGULAR, 10.0, &back));
    assert_true(back);
    assert_true(run_slow_lead(CORMP_PROFILE_AGGRESSIVE, 10.0, &back));
    assert_true(back);
    assert_false(run_slow_lead(CORMP_PROFILE_REGULAR, 22.0, &back));
}

static void every_profile_drives_off_from_standstill_to_the_limit(void **state)
{
    int prof, i;
    (void)state;
    for (prof = 0; prof < CORMP_PROFILE_CUSTOM; prof++) {
        start(prof);
        sim_init(&sim, 1, 14.0);
        sim.v = 0.0;
        for (i = 0; i < 300; i++) {
            (void)cycle();
            assert_true(sim.v <= 14.0 + 1e-6);
        }
        assert_true(sim.v > 13.5);
    }
}

/* Two contexts fed the same inputs give byte-identical outputs. */
static void identical_input_twice_gives_identical_output_bytes(void **state)
{
    cormp_params_t p;
    int i;
    (void)state;
    cormp_params_default(&p);
    assert_int_equal(cormp_init(&ctx, &p), CORMP_OK);
    assert_int_equal(cormp_init(&ctx2, &p), CORMP_OK);
    sim_init(&sim, 3, 20.0);
    sim.v = 17.0;
    add_obj(1, CORMP_CLASS_STATIC, 120.0, 0.0, 0.0, 0.0);
    add_obj(2, CORMP_CLASS_CAR, 10.0, 3.5, 15.0, 0.2);
    add_obj(3, CORMP_CLASS_PEDESTRIAN, 80.0, 9.0, 0.0, -0.5);
    for (i = 0; i < 150; i++) {
        sim_to_world(&sim, &world);
        memset(&out, 0xA5, sizeof out);
        memset(&out2, 0x5A, sizeof out2);
        assert_int_equal(cormp_step(&ctx, &world, sim.now_us, &out), CORMP_OK);
        assert_int_equal(cormp_step(&ctx2, &world, sim.now_us, &out2), CORMP_OK);
        assert_memory_equal(&out, &out2, sizeof out);
        sim_advance(&sim, &out);
    }
    assert_memory_equal(&ctx, &ctx2, sizeof ctx);
}

/* A profile switch takes effect on the next cycle. */
static void profile_switch_takes_effect_next_cycle(void **state)
{
    cormp_params_t p;
    (void)state;
    start(CORMP_PROFILE_REGULAR);
    sim_init(&sim, 1, 20.0);
    sim.v = 15.0;
    (void)cycle();
    assert_int_equal(out.profile, CORMP_PROFILE_REGULAR);
    cormp_params_default(&p);
    p.profile = CORMP_PROFILE_FUEL_EFFICIENT;
    assert_int_equal(cormp_set_params(&ctx, &p), CORMP_OK);
    (void)cycle();
    assert_int_equal(out.profile, CORMP_PROFILE_FUEL_EFFICIENT);
    assert_true(fabs(out.weights[CORMP_R_ENERGY] - 0.4083) < 1e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(static_obstacle_in_right_lane_cormp_changes_left_passes_and_returns_right),
        cmocka_unit_test(red_light_ego_stops_before_the_line_and_starts_on_green),
        cmocka_unit_test(slower_lead_ego_matches_its_speed_and_keeps_the_time_gap),
        cmocka_unit_test(pedestrian_on_crosswalk_ego_stops_before_it_and_goes_once_clear),
        cmocka_unit_test(lane_change_aborted_when_a_fast_car_comes_up_then_retried),
        cmocka_unit_test(lane_change_executed_faster_than_planned_is_continued_not_aborted),
        cmocka_unit_test(lane_change_the_platform_cannot_abort_is_held_not_aborted),
        cmocka_unit_test(lane_change_that_cannot_be_aborted_waits_for_the_car_beside_to_pass),
        cmocka_unit_test(lane_change_that_cannot_be_aborted_is_not_started_into_a_lane_ending_too_soon),
        cmocka_unit_test(exit_three_lanes_over_is_reached_lane_by_lane),
        cmocka_unit_test(solid_line_blocks_the_lane_change_a_dashed_line_allows),
        cmocka_unit_test(busy_three_lane_road_speed_limit_never_exceeded),
        cmocka_unit_test(much_slower_lead_is_passed_slightly_slower_one_followed_by_regular),
        cmocka_unit_test(every_profile_drives_off_from_standstill_to_the_limit),
        cmocka_unit_test(identical_input_twice_gives_identical_output_bytes),
        cmocka_unit_test(profile_switch_takes_effect_next_cycle),
    };
    if (getenv("CORMP_TEST_FILTER") != NULL) {
        cmocka_set_test_filter(getenv("CORMP_TEST_FILTER"));
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
