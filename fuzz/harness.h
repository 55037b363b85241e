/*
 * Shared checks of the fuzz harnesses. A broken invariant prints what broke
 * and aborts, so libFuzzer records the input as a crash.
 *
 * The invariants are the documented contracts of the public API (plan.h,
 * adapter.h): they hold for every input, valid or not.
 */
#ifndef CORMP_FUZZ_HARNESS_H
#define CORMP_FUZZ_HARNESS_H

#include <stddef.h>
#include <stdint.h>

#include "cormp/cormp.h"

#define FUZZ_CHECK(cond, ...)                                                                                  \
    do {                                                                                                       \
        if (!(cond)) {                                                                                         \
            cormp_fuzz_fail(__FILE__, __LINE__, #cond, __VA_ARGS__);                                           \
        }                                                                                                      \
    } while (0)

void cormp_fuzz_fail(const char *file, int line, const char *cond, const char *fmt, ...)
    __attribute__((noreturn, format(printf, 4, 5)));

/* Check one cormp_step / cormp_fallback output against plan.h's contract:
 * enums in range, every number finite, mu in [0, 1], a normal decision is a
 * feasible maneuver, an invalid world gives the STOP fallback with its
 * status, the command within the hard acceleration bounds. st is what
 * cormp_step returned (CORMP_OK for cormp_fallback). */
void cormp_fuzz_check_output(const cormp_output_t *out, cormp_status_t st, const cormp_params_t *p);

/* Write size bytes to a per-process scratch file and return its path (for
 * the readers that take a path: the INI loader, the event log reader). */
const char *cormp_fuzz_tmpfile(const uint8_t *data, size_t size);

/* libFuzzer entry point (also driven by the standalone runner). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif /* CORMP_FUZZ_HARNESS_H */
