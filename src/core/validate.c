/*
 * Validation of a world snapshot: everything that comes from outside is
 * checked before any phase runs (finite numbers, ranges, counts, enums,
 * unique ids, one ego lane). The first error found is returned.
 */
#include <math.h>
#include <string.h>

#include "internal.h"

void cormp_world_clear(cormp_world_t *w)
{
    if (w != NULL) {
        memset(w, 0, sizeof *w);
    }
}

#define FIN(x)                         \
    do {                               \
        if (!isfinite(x)) {            \
            return CORMP_ERR_NOT_FINITE; \
        }                              \
    } while (0)

cormp_status_t cormp_ego_check(const cormp_ego_t *e)
{
    if (e == NULL) {
        return CORMP_ERR_NULL;
    }
    FIN(e->speed_mps);
    FIN(e->accel_mps2);
    FIN(e->yaw_rate_rps);
    FIN(e->lat_offset_m);
    FIN(e->heading_rad);
    FIN(e->length_m);
    FIN(e->width_m);
    if (e->speed_mps < 0.0 || e->speed_mps > CORMP_EGO_SPEED_MAX_MPS || e->length_m <= 0.0 || e->width_m <= 0.0 ||
        e->length_m > CORMP_EGO_LENGTH_MAX_M || e->width_m > CORMP_EGO_WIDTH_MAX_M ||
        fabs(e->heading_rad) > CORMP_EGO_HEADING_MAX_RAD || fabs(e->accel_mps2) > CORMP_EGO_ACCEL_MAX_MPS2 ||
        fabs(e->lat_offset_m) > CORMP_EGO_LAT_OFFSET_MAX_M) {
        return CORMP_ERR_RANGE;
    }
    return CORMP_OK;
}

cormp_status_t cormp_object_check(const cormp_object_t *o)
{
    if (o == NULL) {
        return CORMP_ERR_NULL;
    }
    FIN(o->x_m);
    FIN(o->y_m);
    FIN(o->heading_rad);
    FIN(o->vx_mps);
    FIN(o->vy_mps);
    FIN(o->length_m);
    FIN(o->width_m);
    FIN(o->exist_prob);
    FIN(o->pos_std_m);
    if (o->cls >= CORMP_CLASS_COUNT) {
        return CORMP_ERR_ENUM;
    }
    if (o->length_m <= 0.0 || o->width_m <= 0.0 || o->length_m > CORMP_OBJ_LENGTH_MAX_M ||
        o->width_m > CORMP_OBJ_WIDTH_MAX_M || o->exist_prob < 0.0 || o->exist_prob > 1.0 || o->pos_std_m < 0.0 ||
        o->pos_std_m > CORMP_OBJ_POS_STD_MAX_M || fabs(o->x_m) > CORMP_COORD_MAX_M ||
        fabs(o->y_m) > CORMP_COORD_MAX_M || fabs(o->vx_mps) > CORMP_OBJ_SPEED_MAX_MPS ||
        fabs(o->vy_mps) > CORMP_OBJ_SPEED_MAX_MPS) {
        return CORMP_ERR_RANGE;
    }
    return CORMP_OK;
}

cormp_status_t cormp_lane_check(const cormp_lane_t *l)
{
    int i;
    if (l == NULL) {
        return CORMP_ERR_NULL;
    }
    for (i = 0; i < 4; i++) {
        FIN(l->c[i]);
    }
    FIN(l->x_start_m);
    FIN(l->x_end_m);
    FIN(l->width_m);
    FIN(l->speed_limit_mps);
    if (l->mark_left >= CORMP_MARK_COUNT || l->mark_right >= CORMP_MARK_COUNT || l->type >= CORMP_LANE_TYPE_COUNT ||
        l->restricted > 1) {
        return CORMP_ERR_ENUM;
    }
    /* physical bounds: a lane narrower than 1 m or a limit under 1 m/s is no
     * lane; a centre line steeper than 45 deg, a curvature tighter than 1/10 m
     * or a cubic term above 0.01 is not a road seen from the ego, and such
     * values overflow the polynomials over the horizon (NaN, Inf) */
    if (l->width_m < CORMP_LANE_WIDTH_MIN_M || l->width_m > CORMP_LANE_WIDTH_MAX_M ||
        l->speed_limit_mps < CORMP_SPEED_LIMIT_MIN_MPS || l->speed_limit_mps > CORMP_SPEED_LIMIT_MAX_MPS ||
        !(l->x_start_m < l->x_end_m) || fabs(l->x_start_m) > CORMP_COORD_MAX_M ||
        fabs(l->x_end_m) > CORMP_COORD_MAX_M ||
        fabs(l->c[0]) > CORMP_LANE_C0_MAX || fabs(l->c[1]) > CORMP_LANE_C1_MAX || fabs(l->c[2]) > CORMP_LANE_C2_MAX ||
        fabs(l->c[3]) > CORMP_LANE_C3_MAX || l->rel_index < -CORMP_MAX_LANES || l->rel_index > CORMP_MAX_LANES) {
        return CORMP_ERR_RANGE;
    }
    return CORMP_OK;
}

cormp_status_t cormp_light_check(const cormp_light_t *l)
{
    if (l == NULL) {
        return CORMP_ERR_NULL;
    }
    FIN(l->stop_line_x_m);
    if (l->state >= CORMP_LIGHT_COUNT) {
        return CORMP_ERR_ENUM;
    }
    if (fabs(l->stop_line_x_m) > CORMP_COORD_MAX_M) {
        return CORMP_ERR_RANGE;
    }
    return CORMP_OK;
}

cormp_status_t cormp_crosswalk_check(const cormp_crosswalk_t *c)
{
    if (c == NULL) {
        return CORMP_ERR_NULL;
    }
    FIN(c->x_near_m);
    FIN(c->x_far_m);
    FIN(c->y_right_m);
    FIN(c->y_left_m);
    if (!(c->x_near_m < c->x_far_m) || !(c->y_right_m < c->y_left_m) || fabs(c->x_near_m) > CORMP_COORD_MAX_M ||
        fabs(c->x_far_m) > CORMP_COORD_MAX_M || fabs(c->y_right_m) > CORMP_COORD_MAX_M ||
        fabs(c->y_left_m) > CORMP_COORD_MAX_M) {
        return CORMP_ERR_RANGE;
    }
    return CORMP_OK;
}

/* Open-addressing set of object ids (twice the capacity: at most half full,
 * so a probe sequence is short and always ends at an empty slot). */
#define ID_SLOTS (2 * CORMP_MAX_OBJECTS)
typedef char cormp_id_slots_power_of_two[(ID_SLOTS & (ID_SLOTS - 1)) == 0 ? 1 : -1];

/* 1 if id is already in the set, else inserts it and returns 0. */
static int id_seen(uint32_t *slot, uint8_t *used, uint32_t id)
{
    uint32_t h = ((id * 2654435761u) >> 16) & (ID_SLOTS - 1); /* Knuth's multiplicative hash */
    int probe;
    for (probe = 0; probe < ID_SLOTS; probe++) {
        uint32_t k = (h + (uint32_t)probe) & (ID_SLOTS - 1);
        if (!used[k]) {
            used[k] = 1;
            slot[k] = id;
            return 0;
        }
        if (slot[k] == id) {
            return 1;
        }
    }
    return 1; /* not reached: more ids than slots is refused as CAPACITY first */
}

cormp_status_t cormp_world_check(const cormp_world_t *w)
{
    int i, j, n_ego = 0;
    cormp_status_t st;
    uint32_t id_slot[ID_SLOTS];
    uint8_t id_used[ID_SLOTS];
    if (w == NULL) {
        return CORMP_ERR_NULL;
    }
    if (w->n_obj > CORMP_MAX_OBJECTS || w->n_lane > CORMP_MAX_LANES || w->n_light > CORMP_MAX_LIGHTS ||
        w->n_crosswalk > CORMP_MAX_CROSSWALKS) {
        return CORMP_ERR_CAPACITY;
    }
    st = cormp_ego_check(&w->ego);
    if (st != CORMP_OK) {
        return st;
    }
    memset(id_used, 0, sizeof id_used);
    for (i = 0; i < (int)w->n_obj; i++) {
        st = cormp_object_check(&w->obj[i]);
        if (st != CORMP_OK) {
            return st;
        }
        if (id_seen(id_slot, id_used, w->obj[i].id)) {
            return CORMP_ERR_DUPLICATE;
        }
    }
    for (i = 0; i < (int)w->n_lane; i++) {
        st = cormp_lane_check(&w->lane[i]);
        if (st != CORMP_OK) {
            return st;
        }
        for (j = 0; j < i; j++) {
            if (w->lane[j].id == w->lane[i].id || w->lane[j].rel_index == w->lane[i].rel_index) {
                return CORMP_ERR_DUPLICATE;
            }
        }
        if (w->lane[i].rel_index == 0) {
            n_ego++;
        }
    }
    if (n_ego != 1) {
        return CORMP_ERR_NO_EGO_LANE;
    }
    for (i = 0; i < (int)w->n_light; i++) {
        st = cormp_light_check(&w->light[i]);
        if (st != CORMP_OK) {
            return st;
        }
    }
    for (i = 0; i < (int)w->n_crosswalk; i++) {
        st = cormp_crosswalk_check(&w->crosswalk[i]);
        if (st != CORMP_OK) {
            return st;
        }
    }
    if (w->route.valid > 1) {
        return CORMP_ERR_ENUM;
    }
    if (w->route.valid) {
        FIN(w->route.dist_to_required_m);
        if (w->route.dist_to_required_m < 0.0 || w->route.ap_lane_rel < -CORMP_MAX_LANES ||
            w->route.ap_lane_rel > CORMP_MAX_LANES) {
            return CORMP_ERR_RANGE;
        }
    }
    return CORMP_OK;
}

cormp_status_t cormp_world_validate(const cormp_world_t *w)
{
    return cormp_world_check(w);
}
