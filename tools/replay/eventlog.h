/*
 * LCM event log reader and writer, on static buffers.
 *
 * Record format (all integers big-endian):
 *   uint32 sync word 0xEDA1DA01, int64 event number, int64 utime (us),
 *   int32 channel length, int32 data length, channel bytes, data bytes.
 *
 * The reader never trusts the file: a header whose lengths are implausible is
 * treated as garbage and the reader resynchronises on the next sync word;
 * bytes skipped that way are counted, a record cut off by the end of the file
 * is counted as truncated, a record whose data does not fit the data buffer is
 * skipped whole and reported as oversize (it is still an event: the caller
 * decides how to count it), and utimes going backwards are counted. A
 * record that is not followed by a sync word (or the end of the file) and
 * holds a plausible record header inside its announced data is taken for a
 * header with a corrupt length: it is skipped as garbage up to that header,
 * so one damaged length field does not swallow the records after it.
 */
#ifndef CORMP_REPLAY_EVENTLOG_H
#define CORMP_REPLAY_EVENTLOG_H

#include <stdint.h>
#include <stdio.h>

#include "cormp/status.h"

#define CORMP_EVENTLOG_SYNC 0xEDA1DA01u
#define CORMP_EVENTLOG_HEADER_BYTES 28
/* LCM limits channel names to 63 characters; longer ones are still read. */
#define CORMP_EVENTLOG_CHANNEL_MAX 255
/* Data buffer: larger records are skipped (oversize). */
#define CORMP_EVENTLOG_DATA_MAX (256 * 1024)
/* A header announcing more than this is garbage, not a record. */
#define CORMP_EVENTLOG_DATA_SANE (64 * 1024 * 1024)
/* Read-ahead buffer of the reader. */
#define CORMP_EVENTLOG_IOBUF (1024 * 1024)

typedef struct {
    int64_t eventnum;
    int64_t utime;
    char channel[CORMP_EVENTLOG_CHANNEL_MAX + 1]; /* NUL-terminated */
    int32_t channel_len;
    const uint8_t *data;   /* valid until the next read; NULL when oversize */
    int32_t data_len;      /* as announced by the header */
    uint8_t oversize;      /* 1: data_len > CORMP_EVENTLOG_DATA_MAX, data skipped */
} cormp_event_t;

typedef struct {
    uint64_t records;         /* complete records returned */
    uint64_t oversize;        /* of which had data too large for the buffer */
    uint64_t truncated;       /* records cut off by the end of the file (0 or 1) */
    uint64_t garbage_bytes;   /* bytes skipped while resynchronising */
    uint64_t resyncs;         /* times the reader had to search for the sync word */
    uint64_t backwards_utime; /* records whose utime is below the previous record's */
    uint64_t bytes;           /* bytes consumed from the file */
} cormp_eventlog_stats_t;

typedef struct {
    FILE *fp;
    uint8_t io[CORMP_EVENTLOG_IOBUF];
    size_t io_pos, io_len;
    uint8_t eof;
    uint8_t data[CORMP_EVENTLOG_DATA_MAX];
    int64_t last_utime;
    uint8_t has_last;
    cormp_eventlog_stats_t st;
} cormp_eventlog_reader_t;

/* Open path for reading (rd is reset). CORMP_ERR_IO if it cannot be opened. */
CORMP_CHECK cormp_status_t cormp_eventlog_open(cormp_eventlog_reader_t *rd, const char *path);

/* Read the next complete record into *ev. Returns 1 on a record, 0 at the end
 * of the file (after counting a truncated tail), CORMP_ERR_IO on a read error. */
CORMP_CHECK int cormp_eventlog_next(cormp_eventlog_reader_t *rd, cormp_event_t *ev);

void cormp_eventlog_close(cormp_eventlog_reader_t *rd);

typedef struct {
    FILE *fp;
    char buf[256 * 1024];
    int64_t next_eventnum;
    uint8_t failed;
} cormp_eventlog_writer_t;

/* Create (truncate) path for writing. */
CORMP_CHECK cormp_status_t cormp_eventlog_create(cormp_eventlog_writer_t *wr, const char *path);

/* Append one record, event numbers counting from 0. */
CORMP_CHECK cormp_status_t cormp_eventlog_write(cormp_eventlog_writer_t *wr, const char *channel, int64_t utime,
                                                const void *data, int32_t len);

/* Write raw bytes (tests: garbage between records, a cut-off record). */
CORMP_CHECK cormp_status_t cormp_eventlog_write_raw(cormp_eventlog_writer_t *wr, const void *data, size_t len);

/* Flush and close; CORMP_ERR_IO if any write failed. */
CORMP_CHECK cormp_status_t cormp_eventlog_finish(cormp_eventlog_writer_t *wr);

#endif /* CORMP_REPLAY_EVENTLOG_H */
