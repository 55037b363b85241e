/*
 * cormp world snapshot: everything the planner knows about one instant.
 *
 * Frame: the ego frame, origin at the centre of the ego's footprint, x forward
 * along the ego's heading, y to the left, z up. The ego's front bumper is at
 * x = ego.length_m / 2. Metres, seconds,
 * radians, m/s, m/s^2. All velocities are ground velocities expressed in the
 * ego frame axes (not relative to the ego).
 *
 * Lanes are addressed by their relative index: 0 is the lane the ego is in,
 * +1 the lane to its left, -1 the lane to its right, and so on. Lane ids are
 * stable across cycles (the perception's own ids); relative indices are not,
 * they shift when the ego crosses a lane boundary.
 *
 * Every array has a capacity constant and a count next to it. The caller
 * fills a snapshot and passes it to cormp_step(); the core validates it and
 * never keeps a pointer to it.
 */
#ifndef CORMP_WORLD_H
#define CORMP_WORLD_H

#include <stdint.h>

#define CORMP_MAX_OBJECTS 64
#define CORMP_MAX_LANES 8
#define CORMP_MAX_LIGHTS 8
#define CORMP_MAX_CROSSWALKS 4

/* Physical bounds of a lane (cormp_world_validate, CORMP_ERR_RANGE). */
#define CORMP_LANE_WIDTH_MIN_M 1.0
#define CORMP_LANE_WIDTH_MAX_M 10.0
#define CORMP_SPEED_LIMIT_MIN_MPS 1.0
#define CORMP_SPEED_LIMIT_MAX_MPS 100.0
#define CORMP_LANE_C0_MAX 1e3   /* m */
#define CORMP_LANE_C1_MAX 1.0   /* -, slope of the centre line */
#define CORMP_LANE_C2_MAX 0.05  /* 1/m */
#define CORMP_LANE_C3_MAX 0.01  /* 1/m^2 */
#define CORMP_COORD_MAX_M 1e4   /* m, largest |x| or |y| of anything in the ego frame (lane span,
                                   object, stop line, crosswalk) */

/* Plausibility bounds of the ego state (cormp_ego_check, CORMP_ERR_RANGE). */
#define CORMP_EGO_SPEED_MAX_MPS 100.0   /* m/s, 0 <= speed_mps <= this */
#define CORMP_EGO_LENGTH_MAX_M 30.0     /* m, 0 < length_m <= this */
#define CORMP_EGO_WIDTH_MAX_M 5.0       /* m, 0 < width_m <= this */
#define CORMP_EGO_ACCEL_MAX_MPS2 50.0   /* m/s^2, |accel_mps2| <= this */
#define CORMP_EGO_LAT_OFFSET_MAX_M 20.0 /* m, |lat_offset_m| <= this */
#define CORMP_EGO_HEADING_MAX_RAD 3.2   /* rad, |heading_rad| <= this (pi plus rounding) */

/* Plausibility bounds of a perceived object (cormp_object_check, CORMP_ERR_RANGE);
 * also |x_m|, |y_m| <= CORMP_COORD_MAX_M and exist_prob in [0, 1]. */
#define CORMP_OBJ_LENGTH_MAX_M 50.0     /* m, 0 < length_m <= this */
#define CORMP_OBJ_WIDTH_MAX_M 10.0      /* m, 0 < width_m <= this */
#define CORMP_OBJ_POS_STD_MAX_M 50.0    /* m, 0 <= pos_std_m <= this */
#define CORMP_OBJ_SPEED_MAX_MPS 150.0   /* m/s, |vx_mps|, |vy_mps| <= this */

/* Class of a perceived object. */
typedef enum {
    CORMP_CLASS_UNKNOWN = 0,
    CORMP_CLASS_CAR = 1,
    CORMP_CLASS_TRUCK = 2,
    CORMP_CLASS_MOTORBIKE = 3,
    CORMP_CLASS_BICYCLE = 4,
    CORMP_CLASS_PEDESTRIAN = 5,
    CORMP_CLASS_STATIC = 6,
    CORMP_CLASS_COUNT = 7
} cormp_obj_class_t;

/* Lane marking on one side of a lane. */
typedef enum {
    CORMP_MARK_NONE = 0,   /* no marking: crossing allowed (e.g. unmarked road) */
    CORMP_MARK_DASHED = 1, /* crossing allowed */
    CORMP_MARK_SOLID = 2,  /* crossing forbidden */
    CORMP_MARK_DOUBLE = 3, /* double solid: crossing forbidden */
    CORMP_MARK_ROAD_EDGE = 4, /* kerb or road edge: nothing beyond it */
    CORMP_MARK_COUNT = 5
} cormp_marking_t;

/* What a lane is for. */
typedef enum {
    CORMP_LANE_DRIVING = 0,
    CORMP_LANE_ENTRY = 1,     /* on-ramp / acceleration lane */
    CORMP_LANE_EXIT = 2,      /* off-ramp / deceleration lane */
    CORMP_LANE_SHOULDER = 3,  /* never a lane change target */
    CORMP_LANE_BUS = 4,       /* restricted to buses */
    CORMP_LANE_EMERGENCY = 5, /* never a lane change target */
    CORMP_LANE_TYPE_COUNT = 6
} cormp_lane_type_t;

/* State of a traffic light as perceived. */
typedef enum {
    CORMP_LIGHT_UNKNOWN = 0, /* treated as red: fail safe */
    CORMP_LIGHT_RED = 1,
    CORMP_LIGHT_AMBER = 2,
    CORMP_LIGHT_GREEN = 3,
    CORMP_LIGHT_COUNT = 4
} cormp_light_state_t;

typedef struct {
    double speed_mps;      /* >= 0, longitudinal ground speed */
    double accel_mps2;     /* longitudinal acceleration */
    double yaw_rate_rps;
    double lat_offset_m;   /* ego position minus the centre of lane 0, + = left */
    double heading_rad;    /* ego heading minus lane 0 heading, in [-pi, pi] */
    double length_m;       /* > 0 */
    double width_m;        /* > 0 */
} cormp_ego_t;

typedef struct {
    uint32_t id;            /* unique within one snapshot */
    uint8_t cls;            /* cormp_obj_class_t */
    double x_m, y_m;        /* centre of the footprint, ego frame */
    double heading_rad;     /* relative to the ego's x axis */
    double vx_mps, vy_mps;  /* ground velocity in ego axes */
    double length_m;        /* > 0 */
    double width_m;         /* > 0 */
    double exist_prob;      /* [0, 1]; objects below params.min_exist_prob are ignored */
    double pos_std_m;       /* >= 0, 1-sigma position uncertainty */
} cormp_object_t;

typedef struct {
    int32_t id;             /* stable perception id, unique within one snapshot */
    int8_t rel_index;       /* 0 ego lane, +1 left, -1 right; unique */
    /* Centre line in the ego frame: y(x) = c[0] + c[1] x + c[2] x^2 + c[3] x^3,
     * valid for x in [x_start_m, x_end_m]; the lane ends at x_end_m. */
    double c[4];
    double x_start_m, x_end_m;
    double width_m;         /* [1, 10] m */
    uint8_t mark_left;      /* cormp_marking_t */
    uint8_t mark_right;     /* cormp_marking_t */
    double speed_limit_mps; /* [1, 100] m/s */
    uint8_t type;           /* cormp_lane_type_t */
    uint8_t restricted;     /* 1: the ego may not enter (HOV, closed, ...) */
} cormp_lane_t;

typedef struct {
    int32_t lane_id;        /* the lane this light controls (cormp_lane_t.id) */
    uint8_t state;          /* cormp_light_state_t */
    double stop_line_x_m;   /* longitudinal distance to the stop line, ego frame */
} cormp_light_t;

typedef struct {
    double x_near_m, x_far_m; /* longitudinal span of the crossing, x_near < x_far */
    double y_right_m, y_left_m; /* lateral span, y_right < y_left */
} cormp_crosswalk_t;

typedef struct {
    uint8_t valid;                /* 0: no route, the default a-priori policy applies */
    int8_t ap_lane_rel;           /* a-priori lane (relative index) the route wants */
    double dist_to_required_m;    /* distance at which the route needs ap_lane; >= 0, large = no hurry */
} cormp_route_t;

typedef struct {
    int64_t utime_us;             /* time of the snapshot (perception time), microseconds */
    cormp_ego_t ego;
    cormp_object_t obj[CORMP_MAX_OBJECTS];
    uint16_t n_obj;
    cormp_lane_t lane[CORMP_MAX_LANES];
    uint16_t n_lane;
    cormp_light_t light[CORMP_MAX_LIGHTS];
    uint16_t n_light;
    cormp_crosswalk_t crosswalk[CORMP_MAX_CROSSWALKS];
    uint16_t n_crosswalk;
    cormp_route_t route;
} cormp_world_t;

/*
 * What cormp_world_validate() (and cormp_step) accept; the first violation is
 * returned, and cormp_step then plans nothing and returns the fallback:
 *   CORMP_ERR_CAPACITY   a count over its CORMP_MAX_* capacity
 *   CORMP_ERR_NOT_FINITE any NaN or Inf in a double that is read
 *   CORMP_ERR_ENUM       cls, mark_left/right, lane type, light state out of their enums;
 *                        restricted or route.valid not 0/1
 *   CORMP_ERR_RANGE      ego: 0 <= speed <= 100 m/s, 0 < length <= 30 m, 0 < width <= 5 m,
 *                        |heading| <= 3.2 rad, |accel| <= 50 m/s^2, |lat_offset| <= 20 m
 *                        (the CORMP_EGO_* bounds above);
 *                        object: 0 < length <= 50 m, 0 < width <= 10 m, exist_prob in [0, 1],
 *                        0 <= pos_std <= 50 m, |x|, |y| <= 1e4 m, |vx|, |vy| <= 150 m/s
 *                        (CORMP_OBJ_*, CORMP_COORD_MAX_M);
 *                        lane: 1 <= width <= 10 m, 1 <= speed_limit <= 100 m/s, x_start < x_end,
 *                        |x_start|, |x_end| <= 1e4 m, |c[0]| <= 1e3 m, |c[1]| <= 1 (45 deg),
 *                        |c[2]| <= 0.05 1/m (curvature radius >= 10 m), |c[3]| <= 0.01 1/m^2,
 *                        |rel_index| <= CORMP_MAX_LANES (the CORMP_LANE_* bounds above);
 *                        light: |stop_line_x| <= 1e4 m; crosswalk: x_near < x_far, y_right < y_left,
 *                        all within 1e4 m (CORMP_COORD_MAX_M); route (when valid): dist_to_required >= 0,
 *                        |ap_lane_rel| <= CORMP_MAX_LANES
 *   CORMP_ERR_DUPLICATE  two objects with one id, two lanes with one id or one rel_index
 *   CORMP_ERR_NO_EGO_LANE not exactly one lane with rel_index 0
 * A light whose lane_id names no lane is accepted and ignored.
 * The per-element checks cormp_ego_check(), cormp_object_check(),
 * cormp_lane_check(), cormp_light_check() and cormp_crosswalk_check() (plan.h)
 * apply exactly these rules to one element (no counts, ids or ego lane).
 */

/* Clear a snapshot to all zeros: no objects, no lanes. Not plannable as is:
 * add at least the ego lane (rel_index 0) and the ego's size. */
void cormp_world_clear(cormp_world_t *w);

#endif /* CORMP_WORLD_H */
