/*
 * cormp simulator bridge: a thin shared library (libcormp_bridge.so) that
 * gives a simulator the daemon's code path through a foreign function
 * interface. The simulator encodes perception messages with the project's
 * LCM types, hands the bytes in per channel (decoded and validated by the
 * adapter exactly as in cormpd), and gets an encoded MANEUVER message back
 * from each planning cycle.
 *
 * One planner instance per process (static state, no heap). Not thread-safe.
 * Time is passed in (microseconds); it must increase from call to call.
 */
#ifndef CORMP_SIM_BRIDGE_H
#define CORMP_SIM_BRIDGE_H

#include <stdint.h>

/* Reset the planner and the adapter. profile is a cormp_profile_t (not
 * CUSTOM), rate_hz the cycle rate [1, 50], horizon_s the prediction horizon
 * [3, 5]; both <= 0 keep the defaults. Returns 0 or a negative
 * cormp_status_t (invalid parameters: nothing is initialised). */
int cormp_bridge_init(int profile, double rate_hz, double horizon_s);

/* Set one double parameter of cormp_params_t by its field name (e.g.
 * "lc_dwell_s") and re-initialise the planner. Returns 0, CORMP_ERR_CONFIG
 * for an unknown name or the validation status for a bad value. */
int cormp_bridge_set_param(const char *name, double value);

/* Hand one message of input channel ch (cormp_channel_t) to the adapter.
 * Returns 0 when accepted, else the negative status of the rejection. */
int cormp_bridge_handle(int ch, const void *data, int len, int64_t now_us);

/* Run one planning cycle at now_us on the latest accepted inputs (fallback
 * decision when a required input is missing, stale or invalid) and encode
 * the MANEUVER message into out (cap bytes; 2048 is always enough).
 * Returns the encoded length or a negative cormp_status_t. */
int cormp_bridge_step(int64_t now_us, void *out, int cap);

/* One-line explanation of the last decision into buf (NUL-terminated). */
int cormp_bridge_explain(char *buf, int len);

/* Adapter counters of input channel ch: messages received, rejected (all
 * reasons). 0 for a channel out of range. */
uint64_t cormp_bridge_received(int ch);
uint64_t cormp_bridge_rejected(int ch);

/* Cycles run and fallback decisions among them since init. */
uint64_t cormp_bridge_cycles(void);
uint64_t cormp_bridge_fallbacks(void);

#endif /* CORMP_SIM_BRIDGE_H */
