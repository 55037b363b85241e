/*
 * cormp-bench: time cormp_step on generated scenes of 8, 32 and 64 objects.
 *
 *   cormp-bench [--cycles N] [--objects K] [--cpu C] [--rt PRIO] [--warmup W] [--scene treadmill|drive]
 *
 * Each scene is a three-lane road (limit 25 m/s) with K objects drawn by a
 * fixed-seed generator: cars, trucks and motorbikes in the three lanes and in
 * a fourth far lane, static objects, pedestrians near a crosswalk, spread
 * from 80 m behind to 200 m ahead; a traffic light; the ego at 20 m/s. Between
 * cycles the objects move at their velocity and are wrapped back into the
 * window, so every cycle sees a different, equally busy scene. The clock is
 * read here, around cormp_step only (the core never reads a clock).
 * Prints per-cycle median, p99 and max in microseconds for each size, and
 * a checksum of every field of every output over the measured cycles (FNV-1a
 * over the values' bytes, fixed field order), so that a change meant to make
 * cormp_step faster can be checked to leave its outputs bit-identical.
 * Two scenes: "treadmill" (the ego keeps 20 m/s whatever it decides, so dense
 * scenes run into cycles where nothing is feasible; they are counted
 * ("fallbacks") and timed like the others) and "drive" (the ego's speed
 * follows the decision's acceleration, within [0, limit], so it follows its
 * leads as a car would; static objects stand outside the ego lane, which the
 * ego does not leave since lane changes are not driven here). Without
 * --scene both are run.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <sched.h>
#include <sys/mman.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cormp/cormp.h"

#define MAX_CYCLES 100000

static cormp_ctx_t ctx;
static cormp_world_t world;
static cormp_output_t out;
static double samples[MAX_CYCLES];
static double cpu_samples[MAX_CYCLES];
static double worst_cpu_us; /* CPU time of the slowest cycle by the wall clock */
static int n_over;          /* cycles over OVER_US by the wall clock */
#define OVER_US 200.0       /* the max goal per cycle */

/* One planning cycle. A function of its own, never inlined or specialised
 * (also with link-time optimisation, which sees that cormp_step has this one
 * caller), so that bench/callgrind.sh can count each cycle's instructions
 * by its name. */
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((noinline, noclone))
#elif defined(__GNUC__)
__attribute__((noinline))
#endif
static cormp_status_t bench_cycle(int64_t t_us)
{
    return cormp_step(&ctx, &world, t_us, &out);
}

static uint32_t rng_state;
static uint64_t out_hash; /* FNV-1a over every output field of the run */
static int drive_scene; /* the ego's speed follows its decisions */

static uint32_t rng(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return rng_state >> 8;
}

static double uni(double lo, double hi)
{
    return lo + (hi - lo) * (double)(rng() & 0xFFFFu) / 65535.0;
}

static void make_scene(int n_obj)
{
    int i;
    cormp_world_clear(&world);
    world.ego.speed_mps = 20.0;
    world.ego.length_m = 4.6;
    world.ego.width_m = 1.9;
    world.n_lane = 4;
    for (i = 0; i < 4; i++) {
        cormp_lane_t *l = &world.lane[i];
        l->id = 10 + i;
        l->rel_index = (int8_t)(i - 1);
        l->c[0] = 3.5 * (double)(i - 1);
        l->c[2] = 1e-5; /* a gentle curve */
        l->x_start_m = -150.0;
        l->x_end_m = 400.0;
        l->width_m = 3.5;
        l->speed_limit_mps = 25.0;
        l->mark_left = i == 3 ? CORMP_MARK_ROAD_EDGE : CORMP_MARK_DASHED;
        l->mark_right = i == 0 ? CORMP_MARK_ROAD_EDGE : CORMP_MARK_DASHED;
    }
    world.n_light = 1;
    world.light[0].lane_id = 11;
    world.light[0].state = CORMP_LIGHT_GREEN;
    world.light[0].stop_line_x_m = 150.0;
    world.n_crosswalk = 1;
    world.crosswalk[0].x_near_m = 160.0;
    world.crosswalk[0].x_far_m = 164.0;
    world.crosswalk[0].y_right_m = -6.0;
    world.crosswalk[0].y_left_m = 9.0;
    world.n_obj = (uint16_t)n_obj;
    for (i = 0; i < n_obj; i++) {
        cormp_object_t *o = &world.obj[i];
        uint32_t kind = rng() % 10u;
        int lane = (int)(rng() % 4u) - 1;
        memset(o, 0, sizeof *o);
        o->id = (uint32_t)(i + 1);
        o->exist_prob = uni(0.5, 1.0);
        o->pos_std_m = uni(0.05, 0.4);
        o->x_m = uni(-80.0, 200.0);
        o->y_m = 3.5 * (double)lane + uni(-0.4, 0.4);
        if (lane == 0 && o->x_m > -25.0 && o->x_m < 40.0) {
            o->x_m += 65.0; /* keep the ego's own lane clear around it */
        }
        o->length_m = 4.5;
        o->width_m = 1.8;
        if (kind < 6) {
            o->cls = CORMP_CLASS_CAR;
            o->vx_mps = uni(12.0, 28.0);
            o->vy_mps = (kind == 0) ? uni(-0.8, 0.8) : 0.0; /* some change lanes */
        } else if (kind == 6) {
            o->cls = CORMP_CLASS_TRUCK;
            o->length_m = 12.0;
            o->width_m = 2.5;
            o->vx_mps = uni(10.0, 22.0);
        } else if (kind == 7) {
            o->cls = CORMP_CLASS_MOTORBIKE;
            o->width_m = 0.8;
            o->length_m = 2.2;
            o->vx_mps = uni(15.0, 30.0);
        } else if (kind == 8) {
            o->cls = CORMP_CLASS_STATIC;
            o->x_m = uni(120.0, 200.0);
            if (drive_scene && lane == 0) {
                o->y_m += 3.5; /* the ego does not change lanes here: not in its lane */
            }
        } else {
            o->cls = CORMP_CLASS_PEDESTRIAN;
            o->length_m = 0.6;
            o->width_m = 0.6;
            o->x_m = uni(158.0, 166.0);
            o->y_m = uni(-9.0, 12.0);
            o->vy_mps = uni(-1.4, 1.4);
        }
    }
}

/* Move the scene on by one cycle, keeping the objects in the window. */
static void advance(double dt)
{
    int i;
    for (i = 0; i < (int)world.n_obj; i++) {
        cormp_object_t *o = &world.obj[i];
        if (o->cls != CORMP_CLASS_PEDESTRIAN) {
            o->x_m += (o->vx_mps - world.ego.speed_mps) * dt; /* pedestrians stay at the crosswalk */
        }
        o->y_m += o->vy_mps * dt;
        if (o->x_m < -80.0) {
            o->x_m += 280.0;
        } else if (o->x_m > 200.0) {
            o->x_m -= 280.0;
        }
        if (drive_scene) {
            /* the ego follows what is ahead; what closes in from behind does
             * not react to it and is sent back */
            if (fabs(o->y_m) < 2.0 && o->x_m > -25.0 && o->x_m < 0.0 && o->vx_mps > world.ego.speed_mps &&
                o->cls != CORMP_CLASS_PEDESTRIAN) {
                o->x_m = -80.0;
            }
        } else if (fabs(o->y_m) < 2.0 && o->x_m > -25.0 && o->x_m < 40.0 && o->cls != CORMP_CLASS_PEDESTRIAN) {
            /* about to run into the ego, which does not move in this bench:
             * send it back to the far end of the window it came from */
            o->x_m = o->vx_mps < world.ego.speed_mps ? 200.0 : -80.0;
        }
        if (o->y_m > 12.0 || o->y_m < -9.0) {
            o->vy_mps = -o->vy_mps;
        }
    }
}

static void hash_bytes(const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) {
        out_hash = (out_hash ^ (uint64_t)b[i]) * 1099511628211u;
    }
}

#define HASH(field) hash_bytes(&(field), sizeof(field))

/* Field by field, not the struct's bytes: padding is not an output. */
static void hash_output(const cormp_output_t *o)
{
    int m;
    HASH(o->cycle);
    HASH(o->now_us);
    HASH(o->world_utime_us);
    HASH(o->status);
    HASH(o->maneuver);
    HASH(o->fallback);
    HASH(o->lat_mode);
    HASH(o->target_lane_rel);
    HASH(o->target_lane_id);
    HASH(o->target_speed_mps);
    HASH(o->accel_cmd_mps2);
    HASH(o->margin);
    HASH(o->runner_up);
    HASH(o->ap_lane_rel);
    HASH(o->profile);
    HASH(o->weights);
    HASH(o->n_interacting);
    for (m = 0; m < CORMP_N_MANEUVERS; m++) {
        const cormp_eval_t *e = &o->eval[m];
        HASH(e->feasible);
        HASH(e->reject);
        HASH(e->mu);
        HASH(e->state);
        HASH(e->value);
        HASH(e->ttc_min_s);
        HASH(e->min_gap_m);
        HASH(e->target_speed_mps);
        HASH(e->accel_mps2);
        HASH(e->end_s_m);
        HASH(e->target_lane_rel);
        HASH(e->ctrl_x_m);
        HASH(e->ctrl_y_m);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* This thread's CPU time: it does not advance while the thread is not
 * running (preempted by another task, or the virtual CPU taken by the host
 * where the kernel accounts steal time), which the wall clock counts. */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run(int n_obj, int cycles, int warmup)
{
    cormp_params_t p;
    int i, k, n_inter = 0, fb = 0;
    int64_t t_us = 1000000;
    cormp_params_default(&p);
    if (cormp_init(&ctx, &p) != CORMP_OK) {
        fprintf(stderr, "cormp-bench: init failed\n");
        return 1;
    }
    rng_state = 12345u + (uint32_t)n_obj;
    out_hash = 14695981039346656037u;
    make_scene(n_obj);
    for (i = -warmup; i < cycles; i++) {
        double t0, t1, c0, c1;
        cormp_status_t st;
        t_us += 100000;
        c0 = cpu_s();
        t0 = now_s();
        st = bench_cycle(t_us);
        t1 = now_s();
        c1 = cpu_s();
        if (st != CORMP_OK) {
            fprintf(stderr, "cormp-bench: step failed: %s\n", cormp_status_str(st));
            return 1;
        }
        if (i >= 0) {
            samples[i] = (t1 - t0) * 1e6;
            cpu_samples[i] = (c1 - c0) * 1e6;
            hash_output(&out);
            n_inter += out.n_interacting;
            fb += out.fallback != CORMP_FB_NONE;
            if (getenv("CORMP_BENCH_EXPLAIN") != NULL && out.fallback != CORMP_FB_NONE && fb < 4) {
                char buf[600];
                (void)cormp_explain(&out, buf, (int)sizeof buf);
                fprintf(stderr, "cycle %d: %s\n", i, buf);
            }
        }
        if (drive_scene) {
            double v = world.ego.speed_mps + out.accel_cmd_mps2 * 0.1;
            world.ego.speed_mps = v < 0.0 ? 0.0 : (v > 25.0 ? 25.0 : v);
            world.ego.accel_mps2 = out.accel_cmd_mps2;
        }
        advance(0.1);
    }
    {
        /* the slowest cycle by the wall clock, and what it cost in CPU time */
        int worst = 0, over = 0;
        for (i = 0; i < cycles; i++) {
            worst = samples[i] > samples[worst] ? i : worst;
            over += samples[i] > OVER_US;
        }
        worst_cpu_us = cpu_samples[worst];
        n_over = over;
    }
    qsort(samples, (size_t)cycles, sizeof samples[0], cmp_double);
    qsort(cpu_samples, (size_t)cycles, sizeof cpu_samples[0], cmp_double);
    k = (int)((double)cycles * 0.99);
    if (k >= cycles) {
        k = cycles - 1;
    }
    printf("%-9s objects %2d  cycles %d  interacting(mean) %5.1f  median %7.2f us  p99 %7.2f us  max %7.2f us"
           "  fallbacks %d  checksum %016llx\n",
           drive_scene ? "drive" : "treadmill", n_obj, cycles, (double)n_inter / (double)cycles, samples[cycles / 2], samples[k], samples[cycles - 1], fb,
           (unsigned long long)out_hash);
    printf("          thread CPU time: median %7.2f us  p99 %7.2f us  max %7.2f us; the slowest cycle (wall) took %.2f us"
           " of CPU; %d cycle(s) over %.0f us wall\n",
           cpu_samples[cycles / 2], cpu_samples[k], cpu_samples[cycles - 1], worst_cpu_us, n_over, OVER_US);
    return 0;
}

static void usage(void)
{
    puts("usage: cormp-bench [--cycles N (default 5000)] [--objects K (default: 8, 32 and 64)]\n"
         "                   [--warmup W (default 100)] [--cpu C (pin to one core)]\n"
         "                   [--rt PRIO (SCHED_FIFO 1..99 and mlockall, as cormpd's rt_priority\n"
         "                    and lock_memory; needs CAP_SYS_NICE and CAP_IPC_LOCK)]\n"
         "                   [--scene treadmill|drive (default: both)]\n"
         "Times cormp_step on generated scenes; prints median, p99 and max per cycle in microseconds\n"
         "and a checksum of all outputs over the measured cycles (equal outputs, equal checksum).\n"
         "CORMP_BENCH_EXPLAIN=1 prints the explanation of the first fallback cycles to stderr.");
}

/* A whole-number option value in [lo, hi], or -1 with a message. */
static int int_arg(const char *name, const char *text, long lo, long hi)
{
    char *end = NULL;
    long v;
    errno = 0;
    v = strtol(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) {
        fprintf(stderr, "cormp-bench: %s wants a whole number in [%ld, %ld], not '%s'\n", name, lo, hi, text);
        return -1;
    }
    return (int)v;
}

int main(int argc, char **argv)
{
    int cycles = 5000, warmup = 100, objects = 0, i, cpu = -1, scene = -1, sc, rt = 0;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--cycles") == 0 && i + 1 < argc) {
            cycles = int_arg("--cycles", argv[++i], 1, MAX_CYCLES);
            if (cycles < 0) {
                return 2;
            }
        } else if (strcmp(argv[i], "--objects") == 0 && i + 1 < argc) {
            objects = int_arg("--objects", argv[++i], 0, CORMP_MAX_OBJECTS);
            if (objects < 0) {
                return 2;
            }
        } else if (strcmp(argv[i], "--warmup") == 0 && i + 1 < argc) {
            warmup = int_arg("--warmup", argv[++i], 0, 10000000);
            if (warmup < 0) {
                return 2;
            }
        } else if (strcmp(argv[i], "--cpu") == 0 && i + 1 < argc) {
            cpu = int_arg("--cpu", argv[++i], 0, 4095);
            if (cpu < 0) {
                return 2;
            }
        } else if (strcmp(argv[i], "--rt") == 0 && i + 1 < argc) {
            rt = int_arg("--rt", argv[++i], 1, 99);
            if (rt < 0) {
                return 2;
            }
        } else if (strcmp(argv[i], "--scene") == 0 && i + 1 < argc) {
            i++;
            if (strcmp(argv[i], "treadmill") == 0) {
                scene = 0;
            } else if (strcmp(argv[i], "drive") == 0) {
                scene = 1;
            } else {
                fprintf(stderr, "cormp-bench: --scene must be treadmill or drive\n");
                return 2;
            }
        } else {
            usage();
            return strcmp(argv[i], "--help") == 0 ? 0 : 2;
        }
    }
    if (cycles < 1 || cycles > MAX_CYCLES || warmup < 0 || objects < 0 || objects > CORMP_MAX_OBJECTS) {
        fprintf(stderr, "cormp-bench: --cycles must be 1..%d, --objects 0..%d\n", MAX_CYCLES, CORMP_MAX_OBJECTS);
        return 2;
    }
    if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET((size_t)cpu, &set);
        if (sched_setaffinity(0, sizeof set, &set) != 0) {
            perror("cormp-bench: sched_setaffinity");
            return 1;
        }
    }
    if (rt > 0) {
        struct sched_param sp;
        memset(&sp, 0, sizeof sp);
        sp.sched_priority = rt;
        if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
            perror("cormp-bench: --rt: mlockall");
            return 1;
        }
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
            perror("cormp-bench: --rt: SCHED_FIFO");
            return 1;
        }
    }
    for (sc = 0; sc < 2; sc++) {
        if (scene >= 0 && sc != scene) {
            continue;
        }
        drive_scene = sc;
        if (objects > 0) {
            if (run(objects, cycles, warmup)) {
                return 1;
            }
        } else if (run(8, cycles, warmup) || run(32, cycles, warmup) || run(64, cycles, warmup)) {
            return 1;
        }
    }
    return 0;
}
