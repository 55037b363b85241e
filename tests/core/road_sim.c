#include "road_sim.h"

#include <math.h>
#include <string.h>

void sim_init(sim_t *s, int n_lanes, double limit_mps)
{
    int i;
    memset(s, 0, sizeof *s);
    s->n_lanes = n_lanes;
    for (i = 0; i < SIM_MAX_LANES; i++) {
        s->limit_mps[i] = limit_mps;
        s->mark_between[i] = CORMP_MARK_DASHED;
        s->lane_type[i] = CORMP_LANE_DRIVING;
        s->lane_end_X[i] = 1e6;
    }
    s->road_end_X = 1e6;
    s->length = 4.6;
    s->width = 1.9;
    s->now_us = 1000000;
    s->dt_s = 0.1;
}

int sim_ego_lane(const sim_t *s)
{
    int l = (int)floor(s->Y / SIM_LANE_W + 0.5);
    if (l < 0) {
        l = 0;
    }
    if (l >= s->n_lanes) {
        l = s->n_lanes - 1;
    }
    return l;
}

void sim_to_world(const sim_t *s, cormp_world_t *w)
{
    int i, e = sim_ego_lane(s);
    cormp_world_clear(w);
    w->utime_us = s->now_us;
    w->ego.speed_mps = s->v;
    w->ego.accel_mps2 = s->a;
    w->ego.length_m = s->length;
    w->ego.width_m = s->width;
    w->ego.lat_offset_m = s->Y - (double)e * SIM_LANE_W;
    w->ego.heading_rad = s->heading;
    w->n_lane = (uint16_t)s->n_lanes;
    for (i = 0; i < s->n_lanes; i++) {
        cormp_lane_t *l = &w->lane[i];
        l->id = 100 + i;
        l->rel_index = (int8_t)(i - e);
        l->c[0] = (double)i * SIM_LANE_W - s->Y;
        l->x_start_m = -200.0;
        l->x_end_m = (s->lane_end_X[i] < s->road_end_X ? s->lane_end_X[i] : s->road_end_X) - s->X;
        if (l->x_end_m > 1000.0) {
            l->x_end_m = 1000.0;
        }
        l->width_m = SIM_LANE_W;
        l->mark_right = i == 0 ? CORMP_MARK_ROAD_EDGE : s->mark_between[i - 1];
        l->mark_left = i == s->n_lanes - 1 ? CORMP_MARK_ROAD_EDGE : s->mark_between[i];
        l->speed_limit_mps = s->limit_mps[i];
        l->type = s->lane_type[i];
        l->restricted = s->restricted[i];
    }
    w->n_obj = (uint16_t)s->n_obj;
    for (i = 0; i < s->n_obj; i++) {
        const sim_obj_t *o = &s->obj[i];
        cormp_object_t *d = &w->obj[i];
        d->id = o->id;
        d->cls = o->cls;
        d->x_m = o->X - s->X;
        d->y_m = o->Y - s->Y;
        d->heading_rad = 0.0;
        d->vx_mps = o->vx;
        d->vy_mps = o->vy;
        d->length_m = o->length;
        d->width_m = o->width;
        d->exist_prob = 1.0;
        d->pos_std_m = 0.1;
    }
    {
        int n = 0;
        for (i = 0; i < s->n_light; i++) {
            int l;
            for (l = 0; l < s->n_lanes; l++) {
                if ((s->light[i].lane == l || s->light[i].lane < 0) && n < CORMP_MAX_LIGHTS) {
                    w->light[n].lane_id = 100 + l;
                    w->light[n].state = s->light[i].state;
                    w->light[n].stop_line_x_m = s->light[i].X_line - s->X;
                    n++;
                }
            }
        }
        w->n_light = (uint16_t)n;
    }
    w->n_crosswalk = (uint16_t)s->n_cw;
    for (i = 0; i < s->n_cw; i++) {
        w->crosswalk[i].x_near_m = s->cw[i].x_near_m - s->X;
        w->crosswalk[i].x_far_m = s->cw[i].x_far_m - s->X;
        w->crosswalk[i].y_right_m = s->cw[i].y_right_m - s->Y;
        w->crosswalk[i].y_left_m = s->cw[i].y_left_m - s->Y;
    }
}

static double bezier(const double c[4], double u)
{
    double m = 1.0 - u;
    return m * m * m * c[0] + 3.0 * m * m * u * c[1] + 3.0 * m * u * u * c[2] + u * u * u * c[3];
}

void sim_advance(sim_t *s, const cormp_output_t *out)
{
    double dt = s->dt_s, a = out->accel_cmd_mps2, ds;
    int i;
    if (s->v + a * dt < 0.0) {
        ds = s->v > 0.0 ? 0.5 * s->v * (s->v / -a) : 0.0;
        s->v = 0.0;
    } else {
        ds = s->v * dt + 0.5 * a * dt * dt;
        s->v += a * dt;
    }
    if (out->fallback == CORMP_FB_NONE) {
        const cormp_eval_t *e = &out->eval[out->maneuver];
        double D = e->ctrl_x_m[3];
        if (D > 1e-6) {
            double u = ds / D;
            if (u > 1.0) {
                u = 1.0;
            }
            double m = 1.0 - u;
            const double *c = e->ctrl_y_m;
            double dydu = 3.0 * (m * m * (c[1] - c[0]) + 2.0 * m * u * (c[2] - c[1]) + u * u * (c[3] - c[2]));
            s->Y += bezier(c, u) - bezier(c, 0.0);
            s->heading = atan(dydu / D);
        }
    } else {
        s->heading = 0.0;
    }
    s->X += ds;
    s->a = (s->v <= 0.0 && a < 0.0) ? 0.0 : a;
    for (i = 0; i < s->n_obj; i++) {
        s->obj[i].X += s->obj[i].vx * dt;
        s->obj[i].Y += s->obj[i].vy * dt;
    }
    s->now_us += (int64_t)(dt * 1e6 + 0.5);
}

double sim_min_clearance(const sim_t *s)
{
    int i;
    double best = 1e9;
    for (i = 0; i < s->n_obj; i++) {
        const sim_obj_t *o = &s->obj[i];
        double cx = fabs(o->X - s->X) - 0.5 * (o->length + s->length);
        double cy = fabs(o->Y - s->Y) - 0.5 * (o->width + s->width);
        double c = cx > cy ? cx : cy; /* separated along the axis with the larger gap */
        if (c < best) {
            best = c;
        }
    }
    return best;
}

double sim_gap_ahead(const sim_t *s, double *lead_speed)
{
    int i;
    double best = 1e9;
    for (i = 0; i < s->n_obj; i++) {
        const sim_obj_t *o = &s->obj[i];
        if (o->X > s->X && fabs(o->Y - s->Y) < 0.5 * (o->width + s->width)) {
            double g = o->X - s->X - 0.5 * (o->length + s->length);
            if (g < best) {
                best = g;
                if (lead_speed != NULL) {
                    *lead_speed = o->vx;
                }
            }
        }
    }
    return best;
}
