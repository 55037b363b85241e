/*
 * Test fixtures: valid perception messages of a simple scene (a straight
 * two-lane road, ego in the right lane at 20 m/s, one car ahead) and their
 * encoding, shared by the adapter and daemon tests.
 */
#ifndef CORMP_TESTS_TESTMSG_H
#define CORMP_TESTS_TESTMSG_H

#include <stdint.h>

#include "cormp_command_msg_t.h"
#include "cormp_ego_msg_t.h"
#include "cormp_objects_msg_t.h"
#include "cormp_road_msg_t.h"
#include "cormp_route_msg_t.h"
#include "cormp_signals_msg_t.h"

#define TESTMSG_MAX_BYTES 65536

void testmsg_ego(cormp_ego_msg_t *m, int64_t utime, int64_t seq);
/* n objects: ids 100.., a car every 30 m ahead in the ego lane. */
void testmsg_objects(cormp_objects_msg_t *m, int64_t utime, int64_t seq, int n);
/* Two lanes: rel 0 (id 1, right marking road edge) and rel +1 (id 2), dashed between. */
void testmsg_road(cormp_road_msg_t *m, int64_t utime, int64_t seq);
void testmsg_signals(cormp_signals_msg_t *m, int64_t utime, int64_t seq);
void testmsg_route(cormp_route_msg_t *m, int64_t utime, int64_t seq);
void testmsg_command(cormp_command_msg_t *m, int64_t utime, int64_t seq, int engage, int profile);

/* Encode into buf (TESTMSG_MAX_BYTES); returns the length (aborts on error). */
int testmsg_encode_ego(const cormp_ego_msg_t *m, uint8_t *buf);
int testmsg_encode_objects(const cormp_objects_msg_t *m, uint8_t *buf);
int testmsg_encode_road(const cormp_road_msg_t *m, uint8_t *buf);
int testmsg_encode_signals(const cormp_signals_msg_t *m, uint8_t *buf);
int testmsg_encode_route(const cormp_route_msg_t *m, uint8_t *buf);
int testmsg_encode_command(const cormp_command_msg_t *m, uint8_t *buf);

#endif /* CORMP_TESTS_TESTMSG_H */
