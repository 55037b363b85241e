/*
 * cormp LCM adapter: decode and validate perception messages into static
 * buffers, build the core's world snapshot from the latest valid message of
 * each channel, and encode the planner's outputs.
 *
 * No LCM handle in here: the adapter works on raw message bytes, so the
 * daemon (lcm_handle callbacks), the log player (event log records) and the
 * simulator bridges (bytes from Python) all share this one code path.
 * No heap: everything lives in the caller-owned cormp_adapter_t.
 */
#ifndef CORMP_LCM_ADAPTER_H
#define CORMP_LCM_ADAPTER_H

#include <stdint.h>

#include "cormp/cormp.h"

/* Input channels, in the order of every per-channel array (also in the
 * MANEUVER/STATUS messages' per-channel arrays). */
typedef enum {
    CORMP_CH_EGO = 0,
    CORMP_CH_OBJECTS = 1,
    CORMP_CH_ROAD = 2,
    CORMP_CH_SIGNALS = 3,
    CORMP_CH_ROUTE = 4,
    CORMP_CH_COMMAND = 5,
    CORMP_N_CHANNELS = 6
} cormp_channel_t;

/* Why an input message was rejected (index into the rejected counters). */
typedef enum {
    CORMP_RX_DECODE = 0,        /* truncated or malformed bytes */
    CORMP_RX_FINGERPRINT = 1,   /* wrong LCM type on this channel */
    CORMP_RX_SIZE = 2,          /* bytes left over after the message, or too large */
    CORMP_RX_COUNT = 3,         /* a count negative or over capacity */
    CORMP_RX_NOT_FINITE = 4,    /* NaN or Inf in a numeric field */
    CORMP_RX_ENUM = 5,          /* an enum field outside its members */
    CORMP_RX_RANGE = 6,         /* a value outside its documented range */
    CORMP_RX_UTIME = 7,         /* utime not after the channel's last accepted one */
    CORMP_RX_SEQ = 8,           /* sequence number repeated or went backwards */
    CORMP_RX_DUPLICATE_ID = 9,  /* two objects or lanes share an id / relative index */
    CORMP_RX_NO_EGO_LANE = 10,  /* road without a lane of relative index 0 */
    CORMP_RX_FUTURE = 11,       /* utime too far ahead of the receiver's clock */
    CORMP_RX_UNKNOWN_CHANNEL = 12, /* not one of the configured channels */
    CORMP_N_RX_REASONS = 13
} cormp_rx_reason_t;

#define CORMP_CHANNEL_NAME_MAX 64
#define CORMP_MSG_MAX_BYTES 65536

typedef struct {
    char name[CORMP_N_CHANNELS][CORMP_CHANNEL_NAME_MAX]; /* default CORMP_EGO, ... */
    char out_maneuver[CORMP_CHANNEL_NAME_MAX];          /* default CORMP_MANEUVER */
    char out_status[CORMP_CHANNEL_NAME_MAX];            /* default CORMP_STATUS */
    int64_t stale_us[CORMP_N_CHANNELS]; /* max age of the latest message; ego/objects/road 300 ms, signals 500 ms */
    uint8_t required[CORMP_N_CHANNELS]; /* a required channel that is missing or stale forces the fallback;
                                           default ego, objects, road */
    int64_t max_future_us;              /* reject utimes this far past now, default 1 s */
} cormp_adapter_config_t;

/* Adapter state; fields are private. Sized for static allocation. */
typedef struct cormp_adapter cormp_adapter_t;

/* Names: "ego", "objects", ...; "decode", "fingerprint", ...; never NULL. */
const char *cormp_channel_str(int ch);
const char *cormp_rx_reason_str(int r);

#endif /* CORMP_LCM_ADAPTER_H */
