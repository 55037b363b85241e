/*
 * cormpd: see daemon.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "daemon.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define NS_PER_S 1000000000LL

int64_t cormpd_wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000LL + ts.tv_nsec / 1000;
}

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * NS_PER_S + ts.tv_nsec;
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    cormpd_sub_t *s = (cormpd_sub_t *)user;
    cormpd_t *d = s->d;
    /* A length beyond the adapter's limit is rejected there as SIZE. */
    int len = rbuf->data_size > (uint32_t)CORMP_MSG_MAX_BYTES ? CORMP_MSG_MAX_BYTES + 1 : (int)rbuf->data_size;
    (void)channel;
    /* The adapter counts the reason per channel. */
    if (cormp_adapter_handle(&d->ad, s->ch, rbuf->data, len, d->now_us) != CORMP_OK) {
        d->rx_rejected++;
    }
}

cormp_status_t cormpd_open(cormpd_t *d, const cormpd_config_t *cfg, char *err, size_t errlen)
{
    cormp_status_t st;
    int ch;

    memset(d, 0, sizeof *d);
    d->cfg = *cfg;
    st = cormpd_config_check(cfg, err, errlen);
    if (st != CORMP_OK) {
        return st;
    }
    d->params = cfg->params;
    st = cormp_init(&d->ctx, &d->params);
    if (st != CORMP_OK) {
        /* (void): a diagnostic cut at errlen still says what failed */
        (void)snprintf(err, errlen, "planner parameters refused: %s", cormp_status_str(st));
        return st;
    }
    st = cormp_adapter_init(&d->ad, &cfg->adapter);
    if (st != CORMP_OK) {
        (void)snprintf(err, errlen, "adapter configuration refused: %s", cormp_status_str(st));
        return st;
    }
    d->lcm = lcm_create(cfg->url);
    if (d->lcm == NULL) {
        if (strncmp(cfg->url, "udpm://", 7) == 0) {
            (void)snprintf(err, errlen,
                     "cannot start LCM on '%s'. UDP multicast needs a route: for this machine only run "
                     "'ip link set lo up && ip route add 224.0.0.0/4 dev lo' (as root), or point --url at "
                     "a network with multicast; keep ttl=0 to stay on this host",
                     cfg->url);
        } else {
            (void)snprintf(err, errlen, "cannot start LCM on '%s': check the URL (udpm://ADDR:PORT?ttl=0, memq://)",
                     cfg->url);
        }
        return CORMP_ERR_IO;
    }
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        lcm_subscription_t *s;
        d->sub[ch].d = d;
        d->sub[ch].ch = ch;
        /* Channel names are restricted to characters that are literal in a
         * regular expression (config.c), so the name is the pattern. */
        s = lcm_subscribe(d->lcm, cfg->adapter.name[ch], on_message, &d->sub[ch]);
        if (s == NULL) {
            (void)snprintf(err, errlen, "cannot subscribe to '%s' on '%s'", cfg->adapter.name[ch], cfg->url);
            lcm_destroy(d->lcm);
            d->lcm = NULL;
            return CORMP_ERR_IO;
        }
        if (lcm_subscription_set_queue_capacity(s, cfg->queue_capacity) != 0) {
            (void)snprintf(err, errlen, "cannot set the LCM queue capacity to %d", cfg->queue_capacity);
            lcm_destroy(d->lcm);
            d->lcm = NULL;
            return CORMP_ERR_IO;
        }
    }
    d->engaged = cfg->start_engaged;
    d->last_now_us = INT64_MIN;
    d->next_status_us = INT64_MIN;
    d->last_status = CORMP_OK;
    return CORMP_OK;
}

int cormpd_drain(cormpd_t *d, int64_t now_us)
{
    struct pollfd pfd;
    int n = 0;

    d->now_us = now_us;
    pfd.fd = lcm_get_fileno(d->lcm);
    pfd.events = POLLIN;
    while (n < CORMPD_MAX_DRAIN) {
        int r;
        pfd.revents = 0;
        r = poll(&pfd, 1, 0);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0 || !(pfd.revents & POLLIN)) {
            break;
        }
        if (lcm_handle(d->lcm) != 0) {
            d->lcm_errors++;
            d->window_lcm_errors++;
            return -1;
        }
        n++;
    }
    d->drained_last = n;
    if (n > d->drained_max) {
        d->drained_max = n;
    }
    return n;
}

/* A command from the command channel: engage, and a profile switch through
 * cormp_set_params (refused parameters change nothing, and are counted). */
static void apply_command(cormpd_t *d)
{
    cormp_adapter_command_t cmd;
    if (!cormp_adapter_take_command(&d->ad, &cmd)) {
        return;
    }
    d->commands++;
    if (cmd.engage >= 0) {
        d->engaged = (uint8_t)cmd.engage;
    }
    if (cmd.profile >= 0) {
        cormp_params_t p = d->params;
        p.profile = (uint8_t)cmd.profile;
        if (cmd.profile == CORMP_PROFILE_CUSTOM) {
            memcpy(p.rank, cmd.rank, sizeof p.rank);
        }
        if (cormp_set_params(&d->ctx, &p) == CORMP_OK) {
            d->params = p;
        } else {
            d->commands_rejected++;
        }
    }
}

static void insert_sorted(int32_t *v, int n)
{
    /* insertion sort of at most CORMPD_WINDOW values */
    int i, j;
    for (i = 1; i < n; i++) {
        int32_t x = v[i];
        for (j = i - 1; j >= 0 && v[j] > x; j--) {
            v[j + 1] = v[j];
        }
        v[j + 1] = x;
    }
}

void cormpd_publish_status(cormpd_t *d, int64_t now_us)
{
    cormp_status_info_t info;
    int32_t sorted[CORMPD_WINDOW];
    int n;

    memset(&info, 0, sizeof info);
    info.now_us = now_us;
    info.engaged = d->engaged;
    info.profile = d->params.profile;
    info.last_fallback = d->last_fallback;
    info.stale_mask = d->last_stale_mask;
    info.cycles = d->cycles;
    info.fallbacks = d->fallbacks;
    info.overruns = d->overruns;
    info.health = d->window_lcm_errors > 0 ? 2 : (d->window_fallbacks > 0 ? 1 : 0);
    if (d->n_cycle_us > 0) {
        memcpy(sorted, d->cycle_us, (size_t)d->n_cycle_us * sizeof sorted[0]);
        insert_sorted(sorted, d->n_cycle_us);
        info.cycle_us_min = sorted[0];
        info.cycle_us_median = sorted[d->n_cycle_us / 2];
        info.cycle_us_max = sorted[d->n_cycle_us - 1];
    }
    n = cormp_adapter_encode_status(&d->ad, &info, d->stx, (int)sizeof d->stx);
    if (n <= 0 || lcm_publish(d->lcm, d->cfg.adapter.out_status, d->stx, (unsigned)n) != 0) {
        d->publish_errors++;
    }
    d->n_cycle_us = 0;
    d->window_fallbacks = 0;
    d->window_lcm_errors = 0;
}

cormp_status_t cormpd_tick(cormpd_t *d, int64_t now_us)
{
    cormp_maneuver_meta_t meta;
    cormp_status_t st;
    int64_t t0 = mono_ns();
    int32_t compute_us;
    int n;

    /* The planner needs strictly increasing time; a wall clock stepped back
     * (NTP) must not stop it. */
    if (d->last_now_us != INT64_MIN && now_us <= d->last_now_us) {
        now_us = d->last_now_us + 1;
        d->clock_steps++;
    }
    d->last_now_us = now_us;

    (void)cormpd_drain(d, now_us);
    apply_command(d);

    memset(&meta, 0, sizeof meta);
    st = cormp_adapter_build_world(&d->ad, now_us, &d->world, &meta.stale_mask, meta.age_us);
    if (st == CORMP_OK) {
        st = cormp_step(&d->ctx, &d->world, now_us, &d->out);
    } else {
        cormp_fallback(&d->ctx, now_us, cormp_adapter_fallback_of(st), &d->out);
        d->out.status = st;
    }
    d->cycles++;
    if (d->out.fallback != CORMP_FB_NONE) {
        d->fallbacks++;
        d->window_fallbacks++;
    }
    d->last_fallback = d->out.fallback;
    d->last_stale_mask = meta.stale_mask;
    d->last_status = st;

    compute_us = (int32_t)((mono_ns() - t0) / 1000);
    meta.now_us = now_us;
    meta.engaged = d->engaged;
    meta.compute_us = compute_us;
    n = cormp_adapter_encode_maneuver(&d->ad, &d->out, &meta, d->tx, (int)sizeof d->tx);
    if (n <= 0 || lcm_publish(d->lcm, d->cfg.adapter.out_maneuver, d->tx, (unsigned)n) != 0) {
        d->publish_errors++;
    }
    if (d->n_cycle_us < CORMPD_WINDOW) {
        d->cycle_us[d->n_cycle_us++] = (int32_t)((mono_ns() - t0) / 1000);
    }
    if (d->next_status_us == INT64_MIN || now_us >= d->next_status_us) {
        cormpd_publish_status(d, now_us);
        /* 1 Hz on the planner clock; after a long gap restart from now */
        d->next_status_us = (d->next_status_us == INT64_MIN || now_us - d->next_status_us > 1000000)
                                ? now_us + 1000000
                                : d->next_status_us + 1000000;
    }
    return st;
}

static void ns_to_ts(int64_t ns, struct timespec *ts)
{
    ts->tv_sec = (time_t)(ns / NS_PER_S);
    ts->tv_nsec = (long)(ns % NS_PER_S);
}

void cormpd_run(cormpd_t *d, const volatile sig_atomic_t *stop)
{
    const int64_t period = (int64_t)((double)NS_PER_S / d->params.rate_hz + 0.5);
    int64_t deadline = mono_ns();

    while (!*stop) {
        struct timespec ts;
        int64_t now;
        int r;

        (void)cormpd_tick(d, cormpd_wall_us());
        deadline += period;
        now = mono_ns();
        if (now > deadline) {
            d->overruns++;
            if (now - deadline > period) {
                /* Far behind: skip the missed ticks instead of bursting. */
                deadline = now;
                d->rebases++;
            }
            continue;
        }
        ns_to_ts(deadline, &ts);
        do {
            r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
        } while (r == EINTR && !*stop);
    }
}

void cormpd_close(cormpd_t *d)
{
    if (d->lcm != NULL) {
        lcm_destroy(d->lcm);
        d->lcm = NULL;
    }
}
