/*
 * No heap allocation during cormp_step: malloc, calloc and realloc are
 * wrapped at link time (-Wl,--wrap=...) and counted while the pipeline runs
 * on busy closed-loop scenes, including invalid input and the fallbacks.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cormp/cormp.h"
#include "road_sim.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);

static volatile int armed; /* volatile: malloc is a builtin the compiler assumes reads no globals */
static volatile unsigned long calls;

void *__wrap_malloc(size_t n)
{
    if (armed) {
        calls++;
    }
    return __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t m)
{
    if (armed) {
        calls++;
    }
    return __real_calloc(n, m);
}

void *__wrap_realloc(void *p, size_t n)
{
    if (armed) {
        calls++;
    }
    return __real_realloc(p, n);
}

static cormp_ctx_t ctx;
static sim_t sim;
static cormp_world_t world;
static cormp_output_t out;

static void the_wrapper_sees_an_allocation(void **state)
{
    volatile size_t n = 16;
    char *volatile p;
    (void)state;
    calls = 0;
    armed = 1;
    p = malloc(n);
    armed = 0;
    assert_non_null(p);
    p[0] = 1;
    free(p);
    assert_int_equal(calls, 1); /* the counter works, so zero below means zero */
}

static void pipeline_allocates_nothing_over_many_busy_cycles(void **state)
{
    cormp_params_t p;
    int i;
    char buf[512];
    (void)state;
    cormp_params_default(&p);
    assert_int_equal(cormp_init(&ctx, &p), CORMP_OK);
    sim_init(&sim, 3, 25.0);
    sim.v = 22.0;
    for (i = 0; i < CORMP_MAX_OBJECTS; i++) {
        sim_obj_t *o = &sim.obj[sim.n_obj++];
        memset(o, 0, sizeof *o);
        o->id = (uint32_t)(i + 1);
        o->cls = (uint8_t)(i % 7 == 5 ? CORMP_CLASS_PEDESTRIAN : CORMP_CLASS_CAR);
        o->X = -150.0 + 7.3 * (double)i;
        o->Y = 3.5 * (double)(i % 3) + (o->cls == CORMP_CLASS_PEDESTRIAN ? 9.0 : 0.0);
        o->vx = o->cls == CORMP_CLASS_PEDESTRIAN ? 0.0 : 15.0 + (double)(i % 5);
        o->length = 4.5;
        o->width = 1.8;
    }
    sim.n_light = 1;
    sim.light[0].X_line = 400.0;
    sim.light[0].lane = -1;
    sim.light[0].state = CORMP_LIGHT_RED;
    calls = 0;
    for (i = 0; i < 300; i++) {
        cormp_status_t st;
        sim_to_world(&sim, &world);
        if (i == 100) {
            world.ego.speed_mps = -1.0; /* one invalid snapshot: fallback path */
        }
        armed = 1;
        st = cormp_step(&ctx, &world, sim.now_us, &out);
        if (i == 150) {
            cormp_fallback(&ctx, sim.now_us + 1, CORMP_FB_STALE_INPUT, &out);
        }
        (void)cormp_explain(&out, buf, (int)sizeof buf);
        armed = 0;
        assert_true(st == CORMP_OK || i == 100);
        sim_advance(&sim, &out);
        if (i == 150) {
            sim.now_us += 1000;
        }
    }
    assert_int_equal(calls, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_wrapper_sees_an_allocation),
        cmocka_unit_test(pipeline_allocates_nothing_over_many_busy_cycles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
