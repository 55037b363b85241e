/*
 * Fuzz the event log reader of cormp-replay: the input is a log file, read
 * record by record with cormp_eventlog_next() until the end, and each
 * record's data goes to the adapter on its channel as the replay does.
 *
 * Checked besides memory safety and UB: the reader's accounting (never
 * more bytes than the file, a record is at least a header long, at most
 * one truncated tail), returned records well formed (channel terminated,
 * data present unless oversize, lengths within bounds), and the reader
 * ends (no endless loop) within a bound given by the file size.
 */
#include <stdint.h>
#include <string.h>

#include "adapter.h"
#include "eventlog.h"
#include "harness.h"

static cormp_eventlog_reader_t g_rd;
static cormp_adapter_t g_ad;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = cormp_fuzz_tmpfile(data, size);
    cormp_adapter_config_t cfg;
    cormp_event_t ev;
    uint64_t n = 0;
    int r;

    cormp_adapter_config_default(&cfg);
    FUZZ_CHECK(cormp_adapter_init(&g_ad, &cfg) == CORMP_OK, "adapter init");
    FUZZ_CHECK(cormp_eventlog_open(&g_rd, path) == CORMP_OK, "open");
    for (;;) {
        memset(&ev, 0, sizeof ev);
        r = cormp_eventlog_next(&g_rd, &ev);
        if (r <= 0) {
            FUZZ_CHECK(r == 0, "read error %d on a regular file", r);
            break;
        }
        n++;
        FUZZ_CHECK(n <= size / CORMP_EVENTLOG_HEADER_BYTES, "%llu records from %zu bytes", (unsigned long long)n,
                   size);
        FUZZ_CHECK(ev.channel_len >= 0 && ev.data_len >= 0, "negative lengths %d %d", ev.channel_len, ev.data_len);
        FUZZ_CHECK(memchr(ev.channel, '\0', sizeof ev.channel) != NULL, "channel not terminated");
        if (ev.oversize) {
            FUZZ_CHECK(ev.data == NULL && ev.data_len > CORMP_EVENTLOG_DATA_MAX, "oversize record %d", ev.data_len);
        } else {
            FUZZ_CHECK(ev.data != NULL || ev.data_len == 0, "record without data");
            FUZZ_CHECK(ev.data_len <= CORMP_EVENTLOG_DATA_MAX, "data_len %d", ev.data_len);
            if (ev.data != NULL) {
                cormp_status_t st = cormp_adapter_handle(&g_ad, cormp_adapter_channel_of(&g_ad, ev.channel),
                                                         ev.data, ev.data_len, ev.utime);
                FUZZ_CHECK(st <= CORMP_OK, "handle returned %d", (int)st);
            }
        }
    }
    FUZZ_CHECK(g_rd.st.records == n, "records %llu, returned %llu", (unsigned long long)g_rd.st.records,
               (unsigned long long)n);
    FUZZ_CHECK(g_rd.st.bytes <= size, "consumed %llu of %zu bytes", (unsigned long long)g_rd.st.bytes, size);
    FUZZ_CHECK(g_rd.st.truncated <= 1, "truncated %llu", (unsigned long long)g_rd.st.truncated);
    FUZZ_CHECK(g_rd.st.garbage_bytes <= size, "garbage %llu", (unsigned long long)g_rd.st.garbage_bytes);
    cormp_eventlog_close(&g_rd);
    return 0;
}
