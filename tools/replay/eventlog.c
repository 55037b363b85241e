/*
 * LCM event log reader and writer. See eventlog.h for the record format and
 * the reader's rules for damaged files.
 */
#define _POSIX_C_SOURCE 200809L

#include "eventlog.h"

#include <string.h>

static uint32_t be32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

static int64_t be64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++) {
        v = (v << 8) | (uint64_t)p[i];
    }
    return (int64_t)v;
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void put64(uint8_t *p, int64_t sv)
{
    uint64_t v = (uint64_t)sv;
    for (int i = 7; i >= 0; i--) {
        p[i] = (uint8_t)(v & 0xffu);
        v >>= 8;
    }
}

cormp_status_t cormp_eventlog_open(cormp_eventlog_reader_t *rd, const char *path)
{
    if (rd == NULL || path == NULL) {
        return CORMP_ERR_NULL;
    }
    memset(&rd->st, 0, sizeof rd->st);
    rd->io_pos = 0;
    rd->io_len = 0;
    rd->eof = 0;
    rd->has_last = 0;
    rd->last_utime = 0;
    rd->fp = fopen(path, "rb");
    return rd->fp != NULL ? CORMP_OK : CORMP_ERR_IO;
}

void cormp_eventlog_close(cormp_eventlog_reader_t *rd)
{
    if (rd != NULL && rd->fp != NULL) {
        (void)fclose(rd->fp);
        rd->fp = NULL;
    }
}

/* Make at least n bytes available at io_pos if the file has them; returns
 * the number available (may be less than n only at the end of the file),
 * or -1 on a read error. n <= CORMP_EVENTLOG_IOBUF. */
static long ensure(cormp_eventlog_reader_t *rd, size_t n)
{
    size_t avail = rd->io_len - rd->io_pos;
    if (avail >= n || rd->eof) {
        return (long)avail;
    }
    if (rd->io_pos > 0) {
        memmove(rd->io, rd->io + rd->io_pos, avail);
        rd->io_pos = 0;
        rd->io_len = avail;
    }
    while (rd->io_len < n && !rd->eof) {
        size_t got = fread(rd->io + rd->io_len, 1, sizeof rd->io - rd->io_len, rd->fp);
        rd->io_len += got;
        if (got == 0) {
            if (ferror(rd->fp)) {
                return -1;
            }
            rd->eof = 1;
        }
    }
    return (long)(rd->io_len - rd->io_pos);
}

static void consume(cormp_eventlog_reader_t *rd, size_t n)
{
    rd->io_pos += n;
    rd->st.bytes += n;
}

/* Skip bytes up to the next sync word in the buffered data (or all of it but
 * the last 3 bytes, which may be the start of a sync word). */
static void skip_garbage(cormp_eventlog_reader_t *rd, size_t first_skip)
{
    size_t avail = rd->io_len - rd->io_pos;
    size_t i = first_skip;
    const uint8_t *p = rd->io + rd->io_pos;
    while (i + 4 <= avail && be32(p + i) != CORMP_EVENTLOG_SYNC) {
        i++;
    }
    if (i + 4 > avail) {
        i = (avail >= 3 && !rd->eof) ? avail - 3 : avail;
        if (i < first_skip) {
            i = first_skip;
        }
    }
    rd->st.garbage_bytes += i;
    consume(rd, i);
}

/* Offset (>= from) of a plausible record header (sync word, sane lengths,
 * a printable channel name) in the buffered bytes [from, to) after io_pos,
 * or 0 if there is none. Used to tell a record from a header whose length
 * field is corrupt: real data holds such a header with a probability of
 * about 2^-60 per byte. */
static size_t find_embedded(const cormp_eventlog_reader_t *rd, size_t from, size_t to)
{
    const uint8_t *p = rd->io + rd->io_pos;
    size_t avail = rd->io_len - rd->io_pos;
    if (to > avail) {
        to = avail;
    }
    for (size_t i = from; i + CORMP_EVENTLOG_HEADER_BYTES <= to; i++) {
        if (p[i] != 0xED || be32(p + i) != CORMP_EVENTLOG_SYNC) {
            continue;
        }
        int32_t chlen = (int32_t)be32(p + i + 20);
        int32_t dlen = (int32_t)be32(p + i + 24);
        if (chlen <= 0 || chlen > CORMP_EVENTLOG_CHANNEL_MAX || dlen < 0 || dlen > CORMP_EVENTLOG_DATA_SANE ||
            i + CORMP_EVENTLOG_HEADER_BYTES + (size_t)chlen > avail) {
            continue;
        }
        int printable = 1;
        for (int32_t k = 0; k < chlen && printable; k++) {
            uint8_t c = p[i + CORMP_EVENTLOG_HEADER_BYTES + (size_t)k];
            printable = c > 0x20 && c < 0x7f;
        }
        if (printable) {
            return i;
        }
    }
    return 0;
}

int cormp_eventlog_next(cormp_eventlog_reader_t *rd, cormp_event_t *ev)
{
    if (rd == NULL || ev == NULL || rd->fp == NULL) {
        return CORMP_ERR_NULL;
    }
    uint8_t in_garbage = 0;
    /* Each pass consumes bytes or returns, so the loop ends with the file. */
    for (;;) {
        long avail = ensure(rd, CORMP_EVENTLOG_HEADER_BYTES);
        if (avail < 0) {
            return CORMP_ERR_IO;
        }
        if (avail == 0) {
            return 0;
        }
        const uint8_t *h = rd->io + rd->io_pos;
        if (avail < 4 || be32(h) != CORMP_EVENTLOG_SYNC) {
            if (avail < 4 && rd->eof) {
                /* A few bytes left that cannot hold a sync word. */
                rd->st.garbage_bytes += (uint64_t)avail;
                consume(rd, (size_t)avail);
                return 0;
            }
            if (!in_garbage) {
                rd->st.resyncs++;
                in_garbage = 1;
            }
            skip_garbage(rd, 0);
            continue;
        }
        if (avail < CORMP_EVENTLOG_HEADER_BYTES) {
            /* A sync word, then the end of the file: a cut-off record. */
            rd->st.truncated++;
            consume(rd, (size_t)avail);
            return 0;
        }
        int64_t eventnum = be64(h + 4);
        int64_t utime = be64(h + 12);
        int32_t chlen = (int32_t)be32(h + 20);
        int32_t dlen = (int32_t)be32(h + 24);
        if (chlen <= 0 || chlen > CORMP_EVENTLOG_CHANNEL_MAX || dlen < 0 || dlen > CORMP_EVENTLOG_DATA_SANE) {
            /* A sync word inside garbage (or a corrupt header): not a record. */
            if (!in_garbage) {
                rd->st.resyncs++;
                in_garbage = 1;
            }
            skip_garbage(rd, 1);
            continue;
        }
        size_t head = (size_t)CORMP_EVENTLOG_HEADER_BYTES + (size_t)chlen;
        uint8_t oversize = dlen > CORMP_EVENTLOG_DATA_MAX;
        size_t need = head + (oversize ? 0u : (size_t)dlen);
        /* Also look 4 bytes past the record: the next sync word (or the end). */
        avail = ensure(rd, oversize ? sizeof rd->io : need + 4);
        if (avail < 0) {
            return CORMP_ERR_IO;
        }
        size_t got = (size_t)avail;
        size_t scan_to = oversize ? got : (got < need ? got : need);
        int followed = !oversize && (got == need || (got >= need + 4 && be32(rd->io + rd->io_pos + need) ==
                                                                           CORMP_EVENTLOG_SYNC) ||
                                     (got > need && got < need + 4 && rd->eof));
        if (!followed) {
            size_t off = find_embedded(rd, CORMP_EVENTLOG_HEADER_BYTES, scan_to);
            if (off > 0) {
                /* A corrupt length field: the header is garbage, the embedded record is next. */
                if (!in_garbage) {
                    rd->st.resyncs++;
                    in_garbage = 1;
                }
                rd->st.garbage_bytes += off;
                consume(rd, off);
                continue;
            }
        }
        if (got < need) {
            rd->st.truncated++;
            consume(rd, got);
            return 0;
        }
        h = rd->io + rd->io_pos;
        memcpy(ev->channel, h + CORMP_EVENTLOG_HEADER_BYTES, (size_t)chlen);
        ev->channel[chlen] = '\0';
        ev->channel_len = chlen;
        ev->eventnum = eventnum;
        ev->utime = utime;
        ev->data_len = dlen;
        ev->oversize = oversize;
        if (!oversize) {
            ev->data = h + head;
            consume(rd, need);
        } else {
            ev->data = NULL;
            consume(rd, head);
            size_t left = (size_t)dlen;
            while (left > 0) {
                avail = ensure(rd, 1);
                if (avail < 0) {
                    return CORMP_ERR_IO;
                }
                if (avail == 0) {
                    rd->st.truncated++;
                    return 0;
                }
                size_t take = (size_t)avail < left ? (size_t)avail : left;
                consume(rd, take);
                left -= take;
            }
            rd->st.oversize++;
        }
        if (rd->has_last && utime < rd->last_utime) {
            rd->st.backwards_utime++;
        }
        rd->last_utime = utime;
        rd->has_last = 1;
        rd->st.records++;
        return 1;
    }
}

cormp_status_t cormp_eventlog_create(cormp_eventlog_writer_t *wr, const char *path)
{
    if (wr == NULL || path == NULL) {
        return CORMP_ERR_NULL;
    }
    wr->next_eventnum = 0;
    wr->failed = 0;
    wr->fp = fopen(path, "wb");
    if (wr->fp == NULL) {
        return CORMP_ERR_IO;
    }
    (void)setvbuf(wr->fp, wr->buf, _IOFBF, sizeof wr->buf);
    return CORMP_OK;
}

cormp_status_t cormp_eventlog_write(cormp_eventlog_writer_t *wr, const char *channel, int64_t utime,
                                    const void *data, int32_t len)
{
    if (wr == NULL || wr->fp == NULL || channel == NULL || (data == NULL && len > 0) || len < 0) {
        return CORMP_ERR_NULL;
    }
    size_t chlen = strnlen(channel, CORMP_EVENTLOG_CHANNEL_MAX + 1);
    if (chlen == 0 || chlen > CORMP_EVENTLOG_CHANNEL_MAX) {
        return CORMP_ERR_RANGE;
    }
    uint8_t h[CORMP_EVENTLOG_HEADER_BYTES];
    put32(h, CORMP_EVENTLOG_SYNC);
    put64(h + 4, wr->next_eventnum);
    put64(h + 12, utime);
    put32(h + 20, (uint32_t)chlen);
    put32(h + 24, (uint32_t)len);
    if (fwrite(h, 1, sizeof h, wr->fp) != sizeof h || fwrite(channel, 1, chlen, wr->fp) != chlen ||
        (len > 0 && fwrite(data, 1, (size_t)len, wr->fp) != (size_t)len)) {
        wr->failed = 1;
        return CORMP_ERR_IO;
    }
    wr->next_eventnum++;
    return CORMP_OK;
}

cormp_status_t cormp_eventlog_write_raw(cormp_eventlog_writer_t *wr, const void *data, size_t len)
{
    if (wr == NULL || wr->fp == NULL || (data == NULL && len > 0)) {
        return CORMP_ERR_NULL;
    }
    if (len > 0 && fwrite(data, 1, len, wr->fp) != len) {
        wr->failed = 1;
        return CORMP_ERR_IO;
    }
    return CORMP_OK;
}

cormp_status_t cormp_eventlog_finish(cormp_eventlog_writer_t *wr)
{
    if (wr == NULL || wr->fp == NULL) {
        return CORMP_ERR_NULL;
    }
    int bad = fclose(wr->fp) != 0 || wr->failed;
    wr->fp = NULL;
    return bad ? CORMP_ERR_IO : CORMP_OK;
}
