/*
 * Valid perception messages for the fuzz seeds, the harnesses' preloaded
 * state and the fault-injection tests: a three-lane highway, the ego in the
 * middle lane at 25 m/s, a few cars around it.
 *
 * Each builder fills one generated LCM struct with the given utime and seq;
 * cormp_msgs_encode_*() encode it into buf (cap bytes) and return the length
 * (negative when buf is too small).
 */
#ifndef CORMP_FUZZ_MSGS_H
#define CORMP_FUZZ_MSGS_H

#include <stdint.h>

#include "cormp_command_msg_t.h"
#include "cormp_ego_msg_t.h"
#include "cormp_objects_msg_t.h"
#include "cormp_road_msg_t.h"
#include "cormp_route_msg_t.h"
#include "cormp_signals_msg_t.h"

void cormp_msgs_ego(cormp_ego_msg_t *m, int64_t utime, int64_t seq);
/* n_obj cars (0..64) spread over the three lanes ahead and behind. */
void cormp_msgs_objects(cormp_objects_msg_t *m, int64_t utime, int64_t seq, int n_obj);
void cormp_msgs_road(cormp_road_msg_t *m, int64_t utime, int64_t seq);
/* One light (state) on the ego lane 80 m ahead and one crosswalk beyond it. */
void cormp_msgs_signals(cormp_signals_msg_t *m, int64_t utime, int64_t seq, int light_state);
void cormp_msgs_route(cormp_route_msg_t *m, int64_t utime, int64_t seq);
void cormp_msgs_command(cormp_command_msg_t *m, int64_t utime, int64_t seq, int engage, int profile);

/* Encode a valid message of input channel ch (cormp_channel_t order: ego,
 * objects, road, signals, route, command) with the defaults above. */
int cormp_msgs_encode_channel(int ch, int64_t utime, int64_t seq, void *buf, int cap);

#endif /* CORMP_FUZZ_MSGS_H */
