/*
 * cormpd configuration: one table of keys shared by the INI file (read with
 * inih) and the command-line flags (getopt_long, one --flag per key).
 *
 *   [lcm]     url, queue_capacity, channel_ego ... channel_command,
 *             channel_maneuver, channel_status
 *   [inputs]  stale_<channel>_ms, require_<channel>, max_future_ms
 *   [daemon]  rate_hz, start_engaged, rt_priority, lock_memory
 *   [planner] profile, rank, horizon_s and every other cormp_params_t field
 *
 * Defaults < config file < flags. Every value is checked when it is set
 * (number syntax, finite, range, enum names) and the whole configuration
 * once more at the end (cormp_params_validate, adapter config).
 */
#ifndef CORMP_DAEMON_CONFIG_H
#define CORMP_DAEMON_CONFIG_H

#include <stddef.h>
#include <stdint.h>

#include "adapter.h"
#include "cormp/cormp.h"

#define CORMPD_URL_MAX 256
/* Longest URL the configuration file takes: "url = " and the URL must fit
 * one line of the INI reader, so that what --check-config prints loads again. */
#define CORMPD_URL_LEN_MAX 160
#define CORMPD_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

typedef struct {
    char url[CORMPD_URL_MAX];
    int queue_capacity;              /* LCM subscription queue per channel, messages; default 1000 */
    uint8_t start_engaged;           /* default 0: engage through the command channel */
    int rt_priority;                 /* SCHED_FIFO priority 1..99 for the loop, 0 = normal scheduling (default) */
    uint8_t lock_memory;             /* mlockall() before the loop, default 0 */
    cormp_adapter_config_t adapter;
    cormp_params_t params;
} cormpd_config_t;

/* What a key is, for --help and the example config. */
typedef struct {
    const char *section;
    const char *key;
    const char *help;
} cormpd_key_info_t;

/* Defaults: adapter and planner defaults, CORMPD_DEFAULT_URL. */
void cormpd_config_default(cormpd_config_t *c);

/* Set one key (section may be NULL: the key names are unique across
 * sections). On error returns CORMP_ERR_CONFIG and writes a message into
 * err ("unknown key", "not a number", "out of range [1, 50]", ...). */
CORMP_CHECK cormp_status_t cormpd_config_set(cormpd_config_t *c, const char *section, const char *key,
                                             const char *value, char *err, size_t errlen);

/* Read an INI file into c (on top of what c holds). Errors name the file
 * and line: "cormpd.ini:12: unknown key 'foo' in [planner]". */
CORMP_CHECK cormp_status_t cormpd_config_load(cormpd_config_t *c, const char *path, char *err, size_t errlen);

/* Final whole-configuration check (planner parameters, adapter config). */
CORMP_CHECK cormp_status_t cormpd_config_check(const cormpd_config_t *c, char *err, size_t errlen);

/* The key table, for flags and help: number of keys and key i. */
int cormpd_config_n_keys(void);
const cormpd_key_info_t *cormpd_config_key(int i);

/* Write the effective configuration as INI text (for --check-config). */
void cormpd_config_print(const cormpd_config_t *c, void *file);

#endif /* CORMP_DAEMON_CONFIG_H */
