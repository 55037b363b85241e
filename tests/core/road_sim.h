/*
 * A small world stepper for the core's scenario tests: a straight road
 * along the world X axis, lanes 3.5 m wide with lane 0 the rightmost,
 * objects at constant velocity, and the ego following the decision's
 * acceleration and path for one cycle. Each cycle the world is converted to
 * the ego frame (the ego's heading is taken along the road).
 */
#ifndef CORMP_TEST_ROAD_SIM_H
#define CORMP_TEST_ROAD_SIM_H

#include <stdint.h>

#include "cormp/cormp.h"

#define SIM_MAX_LANES 4
#define SIM_LANE_W 3.5

typedef struct {
    uint32_t id;
    uint8_t cls;
    double X, Y, vx, vy, length, width;
} sim_obj_t;

typedef struct {
    double X_line;
    int lane;            /* world lane index; -1: every lane */
    uint8_t state;
} sim_light_t;

typedef struct {
    /* road */
    int n_lanes;
    double limit_mps[SIM_MAX_LANES];
    uint8_t mark_between[SIM_MAX_LANES]; /* marking between lane i and i+1 */
    uint8_t lane_type[SIM_MAX_LANES];
    uint8_t restricted[SIM_MAX_LANES];
    double road_end_X;                  /* lanes end here (large: no end) */
    double lane_end_X[SIM_MAX_LANES];   /* and lane i here, if earlier (large: no end) */
    /* ego */
    double X, Y, v, a, length, width;
    double heading;                     /* relative to the road, from the path followed */
    /* others */
    int n_obj;
    sim_obj_t obj[CORMP_MAX_OBJECTS];
    int n_light;
    sim_light_t light[CORMP_MAX_LIGHTS];
    int n_cw;
    cormp_crosswalk_t cw[CORMP_MAX_CROSSWALKS]; /* in world X/Y */
    /* clock */
    int64_t now_us;
    double dt_s;
} sim_t;

void sim_init(sim_t *s, int n_lanes, double limit_mps);
int sim_ego_lane(const sim_t *s);
void sim_to_world(const sim_t *s, cormp_world_t *w);
/* Move everything by one cycle, the ego following out. */
void sim_advance(sim_t *s, const cormp_output_t *out);
/* Smallest distance between the ego's and any object's footprint edges
 * (negative: they overlap). */
double sim_min_clearance(const sim_t *s);
/* Gap from the ego's front to the rear of the nearest object ahead in the
 * ego's lane (1e9 if none). */
double sim_gap_ahead(const sim_t *s, double *lead_speed);

#endif
