#include "testmsg.h"

#include <stdlib.h>
#include <string.h>

void testmsg_ego(cormp_ego_msg_t *m, int64_t utime, int64_t seq)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->speed_mps = 20.0;
    m->length_m = 4.5;
    m->width_m = 1.8;
    m->odom_x_m = 100.0;
}

void testmsg_objects(cormp_objects_msg_t *m, int64_t utime, int64_t seq, int n)
{
    int i;
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->n_obj = (int16_t)n;
    for (i = 0; i < n && i < CORMP_OBJECTS_MSG_T_MAX_OBJECTS; i++) {
        cormp_object_msg_t *o = &m->obj[i];
        o->id = 100 + i;
        o->cls = 1;
        o->x_m = 30.0 * (i + 1);
        o->y_m = 0.0;
        o->vx_mps = 20.0;
        o->length_m = 4.5;
        o->width_m = 1.8;
        o->exist_prob = 0.9;
        o->pos_std_m = 0.2;
    }
}

static void lane(cormp_lane_msg_t *l, int id, int rel, int mark_left, int mark_right)
{
    memset(l, 0, sizeof *l);
    l->id = id;
    l->rel_index = (int8_t)rel;
    l->c[0] = 3.5 * rel;
    l->x_start_m = -100.0;
    l->x_end_m = 500.0;
    l->width_m = 3.5;
    l->mark_left = (int8_t)mark_left;
    l->mark_right = (int8_t)mark_right;
    l->speed_limit_mps = 30.0;
}

void testmsg_road(cormp_road_msg_t *m, int64_t utime, int64_t seq)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->n_lane = 2;
    lane(&m->lane[0], 1, 0, 1, 4);
    lane(&m->lane[1], 2, 1, 4, 1);
}

void testmsg_signals(cormp_signals_msg_t *m, int64_t utime, int64_t seq)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->n_light = 1;
    m->light[0].lane_id = 1;
    m->light[0].state = 3;
    m->light[0].stop_line_x_m = 200.0;
    m->n_crosswalk = 1;
    m->crosswalk[0].x_near_m = 205.0;
    m->crosswalk[0].x_far_m = 209.0;
    m->crosswalk[0].y_right_m = -5.0;
    m->crosswalk[0].y_left_m = 8.0;
}

void testmsg_route(cormp_route_msg_t *m, int64_t utime, int64_t seq)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->valid = 1;
    m->ap_lane_rel = 0;
    m->dist_to_required_m = 1000.0;
}

void testmsg_command(cormp_command_msg_t *m, int64_t utime, int64_t seq, int engage, int profile)
{
    memset(m, 0, sizeof *m);
    m->utime = utime;
    m->seq = seq;
    m->engage = (int8_t)engage;
    m->profile = (int8_t)profile;
}

#define ENCODE(type, m, buf)                                                    \
    do {                                                                        \
        int n_ = type##_encode(buf, 0, TESTMSG_MAX_BYTES, m);                   \
        if (n_ <= 0) {                                                          \
            abort();                                                            \
        }                                                                       \
        return n_;                                                              \
    } while (0)

int testmsg_encode_ego(const cormp_ego_msg_t *m, uint8_t *buf) { ENCODE(cormp_ego_msg_t, m, buf); }
int testmsg_encode_objects(const cormp_objects_msg_t *m, uint8_t *buf) { ENCODE(cormp_objects_msg_t, m, buf); }
int testmsg_encode_road(const cormp_road_msg_t *m, uint8_t *buf) { ENCODE(cormp_road_msg_t, m, buf); }
int testmsg_encode_signals(const cormp_signals_msg_t *m, uint8_t *buf) { ENCODE(cormp_signals_msg_t, m, buf); }
int testmsg_encode_route(const cormp_route_msg_t *m, uint8_t *buf) { ENCODE(cormp_route_msg_t, m, buf); }
int testmsg_encode_command(const cormp_command_msg_t *m, uint8_t *buf) { ENCODE(cormp_command_msg_t, m, buf); }
