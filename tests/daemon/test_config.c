/*
 * cormpd configuration: keys from the INI file and from flags, and every
 * kind of bad configuration gives a clear message naming the problem.
 * argv[1]: the example config shipped with the project (config/cormpd.ini).
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config.h"

static const char *g_example_ini;
static cormpd_config_t cfg;
static char err[512];
static char path[64];

static int setup(void **state)
{
    (void)state;
    cormpd_config_default(&cfg);
    err[0] = '\0';
    return 0;
}

/* Write text to a fresh temporary file; its name is in path. */
static const char *write_ini(const char *text)
{
    FILE *f;
    int fd;
    snprintf(path, sizeof path, "/tmp/cormpd-test-XXXXXX");
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static cormp_status_t load_text(const char *text)
{
    cormp_status_t st = cormpd_config_load(&cfg, write_ini(text), err, sizeof err);
    unlink(path);
    return st;
}

static void test_defaults_are_valid(void **state)
{
    (void)state;
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_OK);
    assert_string_equal(cfg.url, "udpm://239.255.76.67:7667?ttl=0");
    assert_true(cfg.params.rate_hz == 10.0);
    assert_string_equal(cfg.adapter.name[CORMP_CH_OBJECTS], "CORMP_OBJECTS");
    assert_int_equal(cfg.adapter.stale_us[CORMP_CH_SIGNALS], 500000);
}

/* Every planner parameter is a key, including the commitment timeout and
 * the cap on the lateral growth of the collision margin. */
static void test_commitment_timeout_and_lateral_growth_are_keys(void **state)
{
    (void)state;
    assert_int_equal(load_text("[planner]\nlc_timeout_factor = 3\ngrowth_lat_max_m = 0.25\n"), CORMP_OK);
    assert_true(cfg.params.lc_timeout_factor == 3.0);
    assert_true(cfg.params.growth_lat_max_m == 0.25);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_OK);
    /* out of the planner's range [1, 10]: refused by the check, naming the key */
    assert_int_equal(load_text("[planner]\nlc_timeout_factor = 0.5\n"), CORMP_OK);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "lc_timeout_factor"));
}

static void test_example_config_matches_defaults(void **state)
{
    cormpd_config_t def;
    (void)state;
    cormpd_config_default(&def);
    assert_int_equal(cormpd_config_load(&cfg, g_example_ini, err, sizeof err), CORMP_OK);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_OK);
    /* the shipped example documents the defaults: same bytes once loaded */
    assert_memory_equal(&cfg.adapter, &def.adapter, sizeof def.adapter);
    assert_memory_equal(&cfg.params, &def.params, sizeof def.params);
    assert_string_equal(cfg.url, def.url);
    assert_int_equal(cfg.queue_capacity, def.queue_capacity);
    assert_int_equal(cfg.start_engaged, def.start_engaged);
}

static void test_file_sets_keys(void **state)
{
    (void)state;
    assert_int_equal(load_text("; comment\n[lcm]\nurl = memq://\nchannel_objects = PERCEPTION_OBJECTS\n"
                               "[inputs]\nstale_objects_ms = 150\nrequire_signals = yes\n"
                               "[daemon]\nrate_hz = 20\nstart_engaged = true\n"
                               "[planner]\nprofile = aggressive\nttc_min_s = 2.5\nhorizon_s = 5\n"
                               "ap_policy = current\n"),
                     CORMP_OK);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_OK);
    assert_string_equal(cfg.url, "memq://");
    assert_string_equal(cfg.adapter.name[CORMP_CH_OBJECTS], "PERCEPTION_OBJECTS");
    assert_int_equal(cfg.adapter.stale_us[CORMP_CH_OBJECTS], 150000);
    assert_int_equal(cfg.adapter.required[CORMP_CH_SIGNALS], 1);
    assert_true(cfg.params.rate_hz == 20.0);
    assert_int_equal(cfg.start_engaged, 1);
    assert_int_equal(cfg.params.profile, CORMP_PROFILE_AGGRESSIVE);
    assert_true(cfg.params.ttc_min_s == 2.5);
    assert_true(cfg.params.horizon_s == 5.0);
    assert_int_equal(cfg.params.ap_policy, CORMP_AP_CURRENT);
}

static void test_unknown_key_names_line(void **state)
{
    (void)state;
    assert_int_equal(load_text("[planner]\nttc_min_s = 2\nttc_minimum = 3\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, ":3: unknown key 'ttc_minimum' in [planner]"));
}

static void test_unknown_section_and_misplaced_key(void **state)
{
    (void)state;
    assert_int_equal(load_text("[plannr]\nttc_min_s = 2\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, ":2: unknown section [plannr]"));
    assert_int_equal(load_text("[lcm]\nrate_hz = 10\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "'rate_hz' belongs in [daemon]"));
    assert_int_equal(load_text("url = memq://\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "outside a [section]"));
}

static void test_bad_numbers(void **state)
{
    (void)state;
    assert_int_equal(load_text("[planner]\nttc_min_s = 2.0s\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "ttc_min_s: '2.0s' is not a finite number"));
    assert_int_equal(cormpd_config_set(&cfg, NULL, "horizon_s", "nan", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "horizon_s", "1e999", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "horizon_s", "", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "queue_capacity", "12.5", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "not an integer"));
    assert_int_equal(cormpd_config_set(&cfg, NULL, "start_engaged", "maybe", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "not true or false"));
}

static void test_out_of_range_values(void **state)
{
    (void)state;
    assert_int_equal(cormpd_config_set(&cfg, NULL, "rate_hz", "51", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "out of range [1, 50]"));
    assert_int_equal(cormpd_config_set(&cfg, NULL, "rate_hz", "0.5", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "stale_ego_ms", "-1", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "queue_capacity", "0", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "profile", "sporty", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "not one of regular"));
    assert_int_equal(cormpd_config_set(&cfg, NULL, "rank", "1,2,3,4,5,5", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "rank", "1,2,3,4,5", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "rank", "1,2,3,4,5,6,7", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "channel_ego", "EGO.*", err, sizeof err), CORMP_ERR_CONFIG);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "channel_ego", "", err, sizeof err), CORMP_ERR_CONFIG);
    /* nothing was changed by the refused values */
    assert_true(cfg.params.rate_hz == 10.0);
    assert_string_equal(cfg.adapter.name[CORMP_CH_EGO], "CORMP_EGO");
}

static void test_whole_config_check(void **state)
{
    (void)state;
    /* a value each key accepts alone, but the planner refuses */
    assert_int_equal(cormpd_config_set(&cfg, NULL, "horizon_s", "60", err, sizeof err), CORMP_OK);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "planner parameter 'horizon_s'"));

    cormpd_config_default(&cfg);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "channel_road", "CORMP_EGO", err, sizeof err), CORMP_OK);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "'channel_road'"));
}

static void test_profiles_and_rank(void **state)
{
    (void)state;
    assert_int_equal(cormpd_config_set(&cfg, NULL, "profile", "fuel_efficient", err, sizeof err), CORMP_OK);
    assert_int_equal(cfg.params.profile, CORMP_PROFILE_FUEL_EFFICIENT);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "profile", "CUSTOM", err, sizeof err), CORMP_OK);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "rank", "6, 5, 4, 3, 2, 1", err, sizeof err), CORMP_OK);
    assert_int_equal(cfg.params.rank[0], 6);
    assert_int_equal(cfg.params.rank[5], 1);
    assert_int_equal(cormpd_config_check(&cfg, err, sizeof err), CORMP_OK);
    assert_int_equal(cormpd_config_set(&cfg, NULL, "profile", "1", err, sizeof err), CORMP_OK);
    assert_int_equal(cfg.params.profile, CORMP_PROFILE_AGGRESSIVE);
}

static void test_missing_file(void **state)
{
    (void)state;
    assert_int_equal(cormpd_config_load(&cfg, "/nonexistent/cormpd.ini", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "cannot open"));
    assert_int_equal(cormpd_config_load(&cfg, "/tmp", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "is a directory"));
}

/* Only a regular file is a config: a device reads as empty (defaults), and
 * opening a FIFO would wait for a writer for ever; both are refused at once. */
static void test_non_regular_file_refused(void **state)
{
    char dir[64], fifo[80];
    (void)state;
    assert_int_equal(cormpd_config_load(&cfg, "/dev/null", err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "/dev/null: not a regular file"));
    snprintf(dir, sizeof dir, "/tmp/cormpd-fifo-XXXXXX");
    assert_non_null(mkdtemp(dir));
    snprintf(fifo, sizeof fifo, "%s/cormpd.ini", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    err[0] = '\0';
    assert_int_equal(cormpd_config_load(&cfg, fifo, err, sizeof err), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "not a regular file"));
    assert_int_equal(unlink(fifo), 0);
    assert_int_equal(rmdir(dir), 0);
}

static void test_every_key_has_a_flag_name_and_help(void **state)
{
    int i, n = cormpd_config_n_keys();
    (void)state;
    assert_true(n > 60);
    for (i = 0; i < n; i++) {
        const cormpd_key_info_t *k = cormpd_config_key(i);
        assert_non_null(k);
        assert_true(strlen(k->key) > 0 && strlen(k->key) < 60);
        assert_true(strlen(k->help) > 0);
    }
    assert_null(cormpd_config_key(n));
}

/* What --check-config prints is a file that loads to the same URL; URLs that
 * could not be printed that way (a leading ';' reads back as a comment, a line
 * longer than the INI reader's is cut) are refused when loaded. */
static void test_url_round_trips_through_check_config(void **state)
{
    char text[512], printed[16384], url[CORMPD_URL_LEN_MAX + 2];
    FILE *f;
    (void)state;
    memset(url, 'a', sizeof url);
    memcpy(url, "memq://", 7);
    url[CORMPD_URL_LEN_MAX] = '\0';
    snprintf(text, sizeof text, "[lcm]\nurl=%s\n", url);
    assert_int_equal(load_text(text), CORMP_OK);
    f = fmemopen(printed, sizeof printed - 1, "w");
    assert_non_null(f);
    cormpd_config_print(&cfg, f);
    assert_int_equal(fclose(f), 0);
    cormpd_config_default(&cfg);
    assert_int_equal(load_text(printed), CORMP_OK);
    assert_string_equal(cfg.url, url);

    url[CORMPD_URL_LEN_MAX] = 'a';
    url[CORMPD_URL_LEN_MAX + 1] = '\0';
    snprintf(text, sizeof text, "[lcm]\nurl=%s\n", url);
    assert_int_equal(load_text(text), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "url: "));
    assert_int_equal(load_text("[lcm]\nurl=;memq://\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "not starting with ';'"));
    assert_int_equal(load_text("[lcm]\nurl = memq:// x\n"), CORMP_ERR_CONFIG);
    assert_non_null(strstr(err, "without spaces"));
}

#define T(f) cmocka_unit_test_setup(f, setup)

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        T(test_defaults_are_valid),
        T(test_example_config_matches_defaults),
        T(test_commitment_timeout_and_lateral_growth_are_keys),
        T(test_file_sets_keys),
        T(test_unknown_key_names_line),
        T(test_unknown_section_and_misplaced_key),
        T(test_bad_numbers),
        T(test_out_of_range_values),
        T(test_whole_config_check),
        T(test_profiles_and_rank),
        T(test_missing_file),
        T(test_non_regular_file_refused),
        T(test_every_key_has_a_flag_name_and_help),
        T(test_url_round_trips_through_check_config),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s EXAMPLE_INI\n", argv[0]);
        return 2;
    }
    g_example_ini = argv[1];
    return cmocka_run_group_tests_name("daemon_config", tests, NULL, NULL);
}
