/* Valid perception messages for seeds, harnesses and fault injection. */
#include "msgs.h"

#include <string.h>

void cormp_msgs_ego(cormp_ego_msg_t *m, int64_t utime, int64_t seq)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->speed_mps = 25.0;
    m->accel_mps2 = 0.0;
    m->yaw_rate_rps = 0.0;
    m->lat_offset_m = 0.1;
    m->heading_rad = 0.0;
    m->length_m = 4.6;
    m->width_m = 1.9;
    m->odom_x_m = (double)(utime % 1000000) * 1e-6 * 25.0;
}

void cormp_msgs_objects(cormp_objects_msg_t *m, int64_t utime, int64_t seq, int n_obj)
{
    int i;
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    if (n_obj < 0) {
        n_obj = 0;
    }
    if (n_obj > 64) {
        n_obj = 64;
    }
    m->n_obj = (int16_t)n_obj;
    for (i = 0; i < n_obj; i++) {
        cormp_object_msg_t *o = &m->obj[i];
        int lane = i % 3 - 1;      /* -1, 0, +1 */
        int slot = i / 3;          /* 0 .. 21 */
        o->id = 100 + i;
        o->cls = (int8_t)(i % 7 == 2 ? 2 : 1);
        o->x_m = (slot % 2 == 0 ? 1.0 : -1.0) * (30.0 + 12.0 * (double)(slot / 2));
        o->y_m = 3.5 * (double)lane;
        o->heading_rad = 0.0;
        o->vx_mps = 22.0 + (double)(i % 5);
        o->vy_mps = 0.0;
        o->length_m = o->cls == 2 ? 12.0 : 4.5;
        o->width_m = o->cls == 2 ? 2.5 : 1.8;
        o->exist_prob = 0.95;
        o->pos_std_m = 0.3;
    }
}

void cormp_msgs_road(cormp_road_msg_t *m, int64_t utime, int64_t seq)
{
    int i;
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->n_lane = 3;
    for (i = 0; i < 3; i++) {
        cormp_lane_msg_t *l = &m->lane[i];
        l->id = 10 + i;
        l->rel_index = (int8_t)(i - 1);
        l->c[0] = 3.5 * (double)(i - 1) - 0.1;
        l->x_start_m = -100.0;
        l->x_end_m = 300.0;
        l->width_m = 3.5;
        l->mark_left = (int8_t)(i == 2 ? 4 : 1);
        l->mark_right = (int8_t)(i == 0 ? 4 : 1);
        l->speed_limit_mps = 33.3;
        l->type = 0;
        l->restricted = 0;
    }
}

void cormp_msgs_signals(cormp_signals_msg_t *m, int64_t utime, int64_t seq, int light_state)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->n_light = 1;
    m->light[0].lane_id = 11;
    m->light[0].state = (int8_t)light_state;
    m->light[0].stop_line_x_m = 80.0;
    m->n_crosswalk = 1;
    m->crosswalk[0].x_near_m = 82.0;
    m->crosswalk[0].x_far_m = 86.0;
    m->crosswalk[0].y_right_m = -6.0;
    m->crosswalk[0].y_left_m = 6.0;
}

void cormp_msgs_route(cormp_route_msg_t *m, int64_t utime, int64_t seq)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->valid = 1;
    m->ap_lane_rel = -1;
    m->dist_to_required_m = 800.0;
}

void cormp_msgs_command(cormp_command_msg_t *m, int64_t utime, int64_t seq, int engage, int profile)
{
    int i;
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->engage = (int8_t)engage;
    m->profile = (int8_t)profile;
    for (i = 0; i < 6; i++) {
        m->rank[i] = (int8_t)(profile == 3 ? 6 - i : 0);
    }
}

int cormp_msgs_encode_channel(int ch, int64_t utime, int64_t seq, void *buf, int cap)
{
    /* static: the objects message is 5 KB, keep it off small stacks */
    static union {
        cormp_ego_msg_t ego;
        cormp_objects_msg_t objects;
        cormp_road_msg_t road;
        cormp_signals_msg_t signals;
        cormp_route_msg_t route;
        cormp_command_msg_t command;
    } u;
    switch (ch) {
    case 0:
        cormp_msgs_ego(&u.ego, utime, seq);
        return cormp_ego_msg_t_encode(buf, 0, cap, &u.ego);
    case 1:
        cormp_msgs_objects(&u.objects, utime, seq, 6);
        return cormp_objects_msg_t_encode(buf, 0, cap, &u.objects);
    case 2:
        cormp_msgs_road(&u.road, utime, seq);
        return cormp_road_msg_t_encode(buf, 0, cap, &u.road);
    case 3:
        cormp_msgs_signals(&u.signals, utime, seq, 3);
        return cormp_signals_msg_t_encode(buf, 0, cap, &u.signals);
    case 4:
        cormp_msgs_route(&u.route, utime, seq);
        return cormp_route_msg_t_encode(buf, 0, cap, &u.route);
    case 5:
        cormp_msgs_command(&u.command, utime, seq, 1, 1);
        return cormp_command_msg_t_encode(buf, 0, cap, &u.command);
    default:
        return -1;
    }
}
