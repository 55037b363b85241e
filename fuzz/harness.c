/* Shared checks of the fuzz harnesses (see harness.h). */
#define _POSIX_C_SOURCE 200809L
#include "harness.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void cormp_fuzz_fail(const char *file, int line, const char *cond, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s:%d: invariant broken: %s: ", file, line, cond);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    abort();
}

static int finite_in(double v, double lo, double hi)
{
    return isfinite(v) && v >= lo && v <= hi;
}

void cormp_fuzz_check_output(const cormp_output_t *out, cormp_status_t st, const cormp_params_t *p)
{
    int i, k;
    FUZZ_CHECK(out->maneuver < CORMP_N_MANEUVERS, "maneuver %u", out->maneuver);
    FUZZ_CHECK(out->fallback < CORMP_FB_COUNT, "fallback %u", out->fallback);
    FUZZ_CHECK(out->lat_mode < CORMP_LAT_COUNT, "lat_mode %u", out->lat_mode);
    FUZZ_CHECK(out->profile < CORMP_PROFILE_COUNT, "profile %u", out->profile);
    FUZZ_CHECK(out->status == (int32_t)st, "out->status %d, returned %d", out->status, (int)st);
    if (st != CORMP_OK) {
        FUZZ_CHECK(out->fallback == CORMP_FB_INVALID_INPUT, "status %s but fallback %u", cormp_status_str(st),
                   out->fallback);
        FUZZ_CHECK(out->maneuver == CORMP_M_STOP, "invalid input but maneuver %u", out->maneuver);
    }
    if (out->fallback == CORMP_FB_NONE) {
        FUZZ_CHECK(out->eval[out->maneuver].feasible == 1, "decision %s is not feasible",
                   cormp_maneuver_str(out->maneuver));
        /* negative when hysteresis or a held lane change keeps a lower V (decision.c) */
        FUZZ_CHECK(finite_in(out->margin, -1.0, 1.0), "margin %g", out->margin);
    }
    FUZZ_CHECK(isfinite(out->target_speed_mps) && out->target_speed_mps >= 0.0, "target speed %g",
               out->target_speed_mps);
    FUZZ_CHECK(finite_in(out->accel_cmd_mps2, p->a_min_mps2 - 1e-9, p->a_max_mps2 + 1e-9),
               "accel_cmd %g outside [%g, %g]", out->accel_cmd_mps2, p->a_min_mps2, p->a_max_mps2);
    FUZZ_CHECK(isfinite(out->margin), "margin %g", out->margin);
    for (k = 0; k < CORMP_N_RESOURCES; k++) {
        FUZZ_CHECK(finite_in(out->weights[k], 0.0, 1.0), "weight[%d] %g", k, out->weights[k]);
    }
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        const cormp_eval_t *e = &out->eval[i];
        FUZZ_CHECK(e->feasible <= 1, "eval[%d].feasible %u", i, e->feasible);
        FUZZ_CHECK(e->reject < CORMP_REJ_COUNT, "eval[%d].reject %u", i, e->reject);
        FUZZ_CHECK((e->feasible == 1) == (e->reject == CORMP_REJ_NONE), "eval[%d] feasible %u reject %s", i,
                   e->feasible, cormp_reject_str(e->reject));
        FUZZ_CHECK(isfinite(e->value), "eval[%d].value %g", i, e->value);
        for (k = 0; k < CORMP_N_RESOURCES; k++) {
            FUZZ_CHECK(finite_in(e->mu[k], 0.0, 1.0), "eval[%d].mu[%d] %g", i, k, e->mu[k]);
            FUZZ_CHECK(e->state[k] < CORMP_S_COUNT, "eval[%d].state[%d] %u", i, k, e->state[k]);
        }
        if (!e->feasible) {
            FUZZ_CHECK(e->value == 0.0, "infeasible eval[%d].value %g", i, e->value);
        }
        FUZZ_CHECK(isfinite(e->ttc_min_s) && isfinite(e->min_gap_m) && isfinite(e->target_speed_mps) &&
                       isfinite(e->accel_mps2) && isfinite(e->end_s_m),
                   "eval[%d] ttc %g gap %g v %g a %g s %g", i, e->ttc_min_s, e->min_gap_m, e->target_speed_mps,
                   e->accel_mps2, e->end_s_m);
        for (k = 0; k < CORMP_BEZIER_POINTS; k++) {
            FUZZ_CHECK(isfinite(e->ctrl_x_m[k]) && isfinite(e->ctrl_y_m[k]), "eval[%d] control point %d", i, k);
        }
    }
}

static char g_tmp_path[64];

static void remove_tmp(void)
{
    (void)remove(g_tmp_path);
}

const char *cormp_fuzz_tmpfile(const uint8_t *data, size_t size)
{
    FILE *f;
    if (g_tmp_path[0] == '\0') {
        const char *dir = getenv("TMPDIR");
        snprintf(g_tmp_path, sizeof g_tmp_path, "%s/cormp-fuzz-%ld.tmp", dir != NULL && strlen(dir) < 40 ? dir : "/tmp",
                 (long)getpid());
        (void)atexit(remove_tmp);
    }
    f = fopen(g_tmp_path, "wb");
    FUZZ_CHECK(f != NULL, "cannot create %s", g_tmp_path);
    FUZZ_CHECK(size == 0 || fwrite(data, 1, size, f) == size, "cannot write %s", g_tmp_path);
    FUZZ_CHECK(fclose(f) == 0, "cannot close %s", g_tmp_path);
    return g_tmp_path;
}
