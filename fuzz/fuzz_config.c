/*
 * Fuzz the daemon's configuration reader: the input is an INI file, read by
 * cormpd_config_load() (inih underneath) on top of the defaults, then
 * checked with cormpd_config_check() as cormpd does at start-up.
 *
 * Checked besides memory safety and UB:
 *  - an error always comes with a non-empty, NUL-terminated message;
 *  - a configuration that passes the check is one the planner and the
 *    adapter accept (cormp_init, cormp_adapter_init do not refuse it);
 *  - what --check-config prints for it loads and checks again.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "adapter.h"
#include "config.h"
#include "harness.h"

static cormpd_config_t g_cfg, g_cfg2;
static cormp_ctx_t g_ctx;
static cormp_adapter_t g_ad;
static char g_print[64 * 1024];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    const char *path;
    cormp_status_t st;
    FILE *f;
    size_t n;

    if (size > 16384) {
        return 0; /* a config file is small; keep the runs fast */
    }
    path = cormp_fuzz_tmpfile(data, size);
    cormpd_config_default(&g_cfg);
    memset(err, 'x', sizeof err);
    st = cormpd_config_load(&g_cfg, path, err, sizeof err);
    if (st != CORMP_OK) {
        FUZZ_CHECK(st < 0, "load status %d", (int)st);
        FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL && err[0] != '\0', "load error without a message");
        return 0;
    }
    memset(err, 'x', sizeof err);
    st = cormpd_config_check(&g_cfg, err, sizeof err);
    if (st != CORMP_OK) {
        FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL && err[0] != '\0', "check error without a message");
        return 0;
    }
    FUZZ_CHECK(cormp_init(&g_ctx, &g_cfg.params) == CORMP_OK, "checked parameters refused by cormp_init");
    FUZZ_CHECK(cormp_adapter_init(&g_ad, &g_cfg.adapter) == CORMP_OK, "checked channels refused by the adapter");
    FUZZ_CHECK(g_cfg.url[sizeof g_cfg.url - 1] == '\0' && g_cfg.url[0] != '\0', "url not terminated or empty");

    /* --check-config output must be a configuration file that loads again */
    memset(g_print, 0, sizeof g_print);
    f = fmemopen(g_print, sizeof g_print - 1, "w");
    FUZZ_CHECK(f != NULL, "fmemopen");
    cormpd_config_print(&g_cfg, f);
    FUZZ_CHECK(fclose(f) == 0, "print");
    n = strlen(g_print);
    path = cormp_fuzz_tmpfile((const uint8_t *)g_print, n);
    cormpd_config_default(&g_cfg2);
    st = cormpd_config_load(&g_cfg2, path, err, sizeof err);
    FUZZ_CHECK(st == CORMP_OK, "printed configuration does not load: %s\n%s", err, g_print);
    st = cormpd_config_check(&g_cfg2, err, sizeof err);
    FUZZ_CHECK(st == CORMP_OK, "printed configuration does not check: %s\n%s", err, g_print);
    return 0;
}
