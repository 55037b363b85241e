/*
 * Fuzz the output decoders used by cormp-echo and the log player:
 * cormp_adapter_decode_maneuver() and cormp_adapter_decode_status() on raw
 * bytes (first byte picks which), then cormp_adapter_maneuver_to_output()
 * and cormp_explain() on whatever decoded: a MANEUVER from the network can
 * hold any value in every field, and the explanation must still be a
 * bounded, NUL-terminated string.
 */
#include <stdint.h>
#include <string.h>

#include "adapter.h"
#include "harness.h"

static cormp_maneuver_msg_t g_man;
static cormp_status_msg_t g_stat;
static cormp_output_t g_out;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char text[512];
    int len, n;
    if (size < 1) {
        return 0;
    }
    len = size - 1 > (size_t)CORMP_MSG_MAX_BYTES + 1 ? CORMP_MSG_MAX_BYTES + 1 : (int)(size - 1);
    if ((data[0] & 1u) == 0) {
        if (cormp_adapter_decode_maneuver(data + 1, len, &g_man) == CORMP_OK) {
            memset(text, 'x', sizeof text);
            cormp_adapter_maneuver_to_output(&g_man, &g_out);
            n = cormp_explain(&g_out, text, (int)sizeof text);
            FUZZ_CHECK(n >= 0 && memchr(text, '\0', sizeof text) != NULL, "explain returned %d", n);
            FUZZ_CHECK(strlen(text) < sizeof text, "explain overflow");
            /* a short buffer truncates, still terminated */
            memset(text, 'x', sizeof text);
            n = cormp_explain(&g_out, text, 8);
            FUZZ_CHECK(n >= 0 && memchr(text, '\0', 8) != NULL && text[8] == 'x', "explain into 8 bytes");
        }
    } else {
        cormp_status_t st = cormp_adapter_decode_status(data + 1, len, &g_stat);
        FUZZ_CHECK(st == CORMP_OK || st < 0, "decode_status returned %d", (int)st);
    }
    return 0;
}
