/*
 * cormp: the COR-MP maneuver planner. Umbrella header of the core library.
 *
 *   cormp_ctx_t ctx;  cormp_params_t p;  cormp_output_t out;
 *   cormp_params_default(&p);
 *   if (cormp_init(&ctx, &p) < 0) ...;
 *   each cycle: fill a cormp_world_t, then cormp_step(&ctx, &world, now_us, &out);
 */
#ifndef CORMP_CORMP_H
#define CORMP_CORMP_H

#include "cormp/params.h"
#include "cormp/plan.h"
#include "cormp/status.h"
#include "cormp/world.h"

#define CORMP_VERSION_STRING "0.1.0"

#endif /* CORMP_CORMP_H */
