/* Driving the real cormpd binary over LCM udpm (see gd.h). */
#define _POSIX_C_SOURCE 200809L
#include "gd.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "msgs.h"

extern char **environ;

const char *const gd_channel[6] = {"CORMP_EGO", "CORMP_OBJECTS", "CORMP_ROAD",
                                   "CORMP_SIGNALS", "CORMP_ROUTE", "CORMP_COMMAND"};

static uint8_t g_buf[65536];

int64_t gd_wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Every MANEUVER: a decision (fallback 0) only on fresh inputs, and a stale
 * or missing required input always named in stale_mask. */
static void check_maneuver(gd_t *g, const cormp_maneuver_msg_t *m)
{
    int ch;
    for (ch = 0; ch < 3; ch++) {
        int64_t age = m->input_age_us[ch];
        /* -1: never received; other negative ages are utimes a little ahead of
         * the daemon's clock (stamped after the tick read it), i.e. fresh */
        int stale = age == -1 || age > GD_STALE_US;
        int bit = (m->stale_mask >> ch) & 1;
        if (stale && (m->fallback == 0 || !bit) && g->violations++ == 0) {
            snprintf(g->violation, sizeof g->violation,
                     "MANEUVER seq %lld: %s is %lld us old but fallback %d stale_mask 0x%x", (long long)m->seq,
                     gd_channel[ch], (long long)age, m->fallback, (unsigned)(uint8_t)m->stale_mask);
        }
        if (!stale && bit && g->violations++ == 0) {
            snprintf(g->violation, sizeof g->violation, "MANEUVER seq %lld: %s fresh (%lld us) but flagged stale",
                     (long long)m->seq, gd_channel[ch], (long long)age);
        }
    }
    if (m->fallback == 0 && m->status != 0 && g->violations++ == 0) {
        snprintf(g->violation, sizeof g->violation, "MANEUVER seq %lld: status %d without a fallback",
                 (long long)m->seq, m->status);
    }
}

static void on_maneuver(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    gd_t *g = (gd_t *)user;
    (void)channel;
    if (cormp_maneuver_msg_t_decode(rbuf->data, 0, (int)rbuf->data_size, &g->man) != (int)rbuf->data_size) {
        g->man_decode_errors++;
        return;
    }
    g->n_man++;
    if (g->man.fallback != 0) {
        g->n_man_fallback++;
    }
    if (g->man.fallback >= 0 && g->man.fallback < 4) {
        g->n_fb[g->man.fallback]++;
    }
    check_maneuver(g, &g->man);
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    gd_t *g = (gd_t *)user;
    (void)channel;
    if (cormp_status_msg_t_decode(rbuf->data, 0, (int)rbuf->data_size, &g->status) != (int)rbuf->data_size) {
        g->status_decode_errors++;
        return;
    }
    g->n_status++;
    g->last_status_rx_us = mono_us();
}

void gd_pump(gd_t *g, int ms)
{
    int64_t end = mono_us() + (int64_t)ms * 1000;
    for (;;) {
        int64_t left = end - mono_us();
        if (left <= 0) {
            break;
        }
        (void)lcm_handle_timeout(g->lcm, (int)(left / 1000) + 1);
    }
}

int gd_fresh_status(gd_t *g, int ms)
{
    int64_t start = mono_us(), end = start + (int64_t)ms * 1000;
    int n0 = g->n_status;
    /* the first STATUS after start may have been encoded just before it:
     * wait for the second one, or one that arrives 50 ms after the call */
    while (mono_us() < end) {
        (void)lcm_handle_timeout(g->lcm, 20);
        if (g->n_status >= n0 + 2 || (g->n_status > n0 && g->last_status_rx_us > start + 50000)) {
            return 0;
        }
    }
    return -1;
}

void gd_send_raw(gd_t *g, int ch, const void *data, int len)
{
    if (lcm_publish(g->lcm, gd_channel[ch], data, (unsigned)len) == 0) {
        g->sent[ch]++;
    }
}

void gd_send_valid(gd_t *g, int ch, int64_t utime)
{
    int n = cormp_msgs_encode_channel(ch, utime != 0 ? utime : gd_wall_us(), ++g->seq[ch], g_buf,
                                      (int)sizeof g_buf);
    if (n > 0) {
        gd_send_raw(g, ch, g_buf, n);
    }
}

void gd_stream(gd_t *g, int ms, double hz, unsigned skip_mask)
{
    int64_t end = mono_us() + (int64_t)ms * 1000, next = mono_us();
    const int64_t period = (int64_t)(1e6 / hz);
    while (mono_us() < end) {
        int ch;
        for (ch = 0; ch < 3; ch++) {
            if (!(skip_mask & (1u << ch))) {
                gd_send_valid(g, ch, 0);
            }
        }
        next += period;
        for (;;) {
            int64_t left = next - mono_us();
            if (left <= 0) {
                break;
            }
            (void)lcm_handle_timeout(g->lcm, (int)(left / 1000) + 1);
        }
    }
}

int gd_start(gd_t *g, const char *cormpd, int port, double rate_hz, const char *extra_ini)
{
    FILE *f;
    char *argv[4];
    posix_spawn_file_actions_t fa;
    int64_t end;

    memset(g, 0, sizeof *g);
    g->pid = -1;
    snprintf(g->dir, sizeof g->dir, "%s/cormp-gates-XXXXXX", getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
    if (mkdtemp(g->dir) == NULL) {
        perror("mkdtemp");
        return -1;
    }
    snprintf(g->cfg_path, sizeof g->cfg_path, "%s/cormpd.ini", g->dir);
    snprintf(g->log_path, sizeof g->log_path, "%s/cormpd.log", g->dir);
    /* a multicast group and port of its own, ttl=0: nothing leaves the host */
    snprintf(g->url, sizeof g->url, "udpm://239.255.76.%d:%d?ttl=0&recv_buf_size=4194304", 100 + port % 100,
             port);
    f = fopen(g->cfg_path, "w");
    if (f == NULL) {
        perror(g->cfg_path);
        return -1;
    }
    fprintf(f, "[lcm]\nurl = %s\nqueue_capacity = 10000\n[inputs]\nstale_ego_ms = %d\nstale_objects_ms = %d\n"
               "stale_road_ms = %d\n[daemon]\nrate_hz = %g\nstart_engaged = true\n%s\n",
            g->url, GD_STALE_US / 1000, GD_STALE_US / 1000, GD_STALE_US / 1000, rate_hz,
            extra_ini != NULL ? extra_ini : "");
    if (fclose(f) != 0) {
        return -1;
    }

    g->lcm = lcm_create(g->url);
    if (g->lcm == NULL) {
        fprintf(stderr, "gd: lcm_create(%s) failed: udpm needs a multicast route "
                        "(ip route add 224.0.0.0/4 dev lo)\n", g->url);
        return -1;
    }
    lcm_subscribe(g->lcm, "CORMP_MANEUVER", on_maneuver, g);
    lcm_subscribe(g->lcm, "CORMP_STATUS", on_status, g);

    argv[0] = (char *)cormpd;
    argv[1] = (char *)"--config";
    argv[2] = g->cfg_path;
    argv[3] = NULL;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, g->log_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    if (posix_spawn(&g->pid, cormpd, &fa, NULL, argv, environ) != 0) {
        perror(cormpd);
        posix_spawn_file_actions_destroy(&fa);
        g->pid = -1;
        return -1;
    }
    posix_spawn_file_actions_destroy(&fa);
    end = mono_us() + 3000000;
    while (g->n_man == 0 && mono_us() < end) {
        (void)lcm_handle_timeout(g->lcm, 50);
    }
    if (g->n_man == 0) {
        fprintf(stderr, "gd: no MANEUVER from cormpd within 3 s (log %s)\n", g->log_path);
        return -1;
    }
    return 0;
}

int gd_stop(gd_t *g, int ms)
{
    int64_t end = mono_us() + (int64_t)ms * 1000;
    int st = 0;
    if (g->pid <= 0) {
        return -1;
    }
    (void)kill(g->pid, SIGTERM);
    for (;;) {
        pid_t r = waitpid(g->pid, &st, WNOHANG);
        if (r == g->pid) {
            break;
        }
        if (mono_us() > end) {
            fprintf(stderr, "gd: cormpd did not exit within %d ms of SIGTERM: killed\n", ms);
            (void)kill(g->pid, SIGKILL);
            (void)waitpid(g->pid, &st, 0);
            g->pid = -1;
            return -1;
        }
        if (g->lcm != NULL) {
            (void)lcm_handle_timeout(g->lcm, 10);
        }
    }
    g->pid = -1;
    if (WIFSIGNALED(st)) {
        fprintf(stderr, "gd: cormpd died of signal %d\n", WTERMSIG(st));
        return -1;
    }
    return WEXITSTATUS(st);
}

void gd_close(gd_t *g)
{
    if (g->pid > 0) {
        (void)gd_stop(g, 2000);
    }
    if (g->lcm != NULL) {
        lcm_destroy(g->lcm);
        g->lcm = NULL;
    }
    if (g->dir[0] != '\0' && getenv("CORMP_GATES_KEEP") == NULL) {
        (void)unlink(g->cfg_path);
        (void)unlink(g->log_path);
        (void)rmdir(g->dir);
    }
}

long gd_rss_kb(pid_t pid)
{
    char path[64], line[256];
    long kb = -1;
    FILE *f;
    snprintf(path, sizeof path, "/proc/%ld/status", (long)pid);
    f = fopen(path, "r");
    if (f == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, "VmRSS:", 6) == 0) {
            kb = strtol(line + 6, NULL, 10);
            break;
        }
    }
    (void)fclose(f);
    return kb;
}
