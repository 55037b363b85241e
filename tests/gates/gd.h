/*
 * Driving the real cormpd binary over LCM udpm for the fault-injection tests
 * and the soak command: start it with a test configuration (its own udpm
 * port, ttl=0), publish inputs, collect every MANEUVER and STATUS (decoded
 * with the generated C types), check each MANEUVER on arrival, stop it with
 * SIGTERM and wait for it with a bound (a hang is a failure).
 */
#ifndef CORMP_GATES_GD_H
#define CORMP_GATES_GD_H

#include <stdint.h>
#include <sys/types.h>

#include <lcm/lcm.h>

#include "cormp_maneuver_msg_t.h"
#include "cormp_status_msg_t.h"

#define GD_STALE_US 300000 /* stale limit of ego, objects and road in the test config */

typedef struct {
    pid_t pid;
    lcm_t *lcm;
    char dir[128];            /* scratch folder: config, daemon log */
    char cfg_path[192];
    char log_path[192];
    char url[128];
    /* what arrived */
    int n_man, n_status;
    int n_man_fallback;       /* MANEUVERs with fallback != 0 */
    int n_fb[4];              /* MANEUVERs by fallback reason (cormp_fallback_t) */
    cormp_maneuver_msg_t man; /* the latest */
    cormp_status_msg_t status;
    int64_t last_status_rx_us;
    int64_t man_decode_errors, status_decode_errors;
    /* MANEUVERs that planned on stale or missing data without saying so */
    int violations;
    char violation[256];
    /* seq and utime of what this side published, per input channel */
    int64_t seq[6];
    int64_t sent[6];          /* messages published per channel */
} gd_t;

/* Wall clock in microseconds (the clock cormpd compares utimes with). */
int64_t gd_wall_us(void);

/* Write a config (port, rate, extra INI lines appended to [daemon] or any
 * section they open), start cormpd on it, open the LCM side, wait for the
 * first MANEUVER (up to 3 s). Returns 0, or -1 with a message on stderr. */
int gd_start(gd_t *g, const char *cormpd, int port, double rate_hz, const char *extra_ini);

/* Handle LCM traffic for ms milliseconds. */
void gd_pump(gd_t *g, int ms);

/* Wait (up to ms) for a STATUS sent after the call: the counters then cover
 * everything published before it. Returns 0 or -1 on timeout. */
int gd_fresh_status(gd_t *g, int ms);

/* Publish one valid message of channel ch (0 ego .. 5 command) with utime
 * (0: now) and the channel's next sequence number. */
void gd_send_valid(gd_t *g, int ch, int64_t utime);
/* Publish raw bytes on channel ch (counts as sent). */
void gd_send_raw(gd_t *g, int ch, const void *data, int len);

/* Publish valid ego, objects and road every 1/hz s for ms milliseconds,
 * skipping the channels whose bit is set in skip_mask, handling traffic in
 * between. */
void gd_stream(gd_t *g, int ms, double hz, unsigned skip_mask);

/* SIGTERM, then wait up to ms for the exit. Returns the exit status, or -1
 * if it hung (then it is killed) or died of a signal. */
int gd_stop(gd_t *g, int ms);

/* Close the LCM side and remove the scratch folder. */
void gd_close(gd_t *g);

/* Resident set size of pid in kB (VmRSS of /proc/PID/status), -1 if gone. */
long gd_rss_kb(pid_t pid);

/* Channel names of the test configuration, by input channel index. */
extern const char *const gd_channel[6];

#endif /* CORMP_GATES_GD_H */
