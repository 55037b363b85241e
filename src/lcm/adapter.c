/*
 * cormp LCM adapter: see adapter.h for the contract.
 *
 * Every message is decoded into the adapter's scratch union, validated
 * field by field, and only then converted into the per-channel "latest"
 * copy, so a rejected message never changes what is planned on.
 */
#include "adapter.h"

#include <math.h>
#include <string.h>

/* Plausibility bounds: a message the adapter accepts must give a world the
 * core accepts (cormp_world_check), or the planner falls back every cycle
 * while STATUS counts no rejection. The checks below use the core's public
 * bounds (world.h) and give each rejection its reason; after them every
 * converted element also goes through the core's own per-element check
 * (plan.h), so a bound the core adds later cannot be missed here. Objects,
 * many per message, are checked by the core's check alone (see
 * check_object). */

static const char *const k_default_names[CORMP_N_CHANNELS] = {
    "CORMP_EGO", "CORMP_OBJECTS", "CORMP_ROAD", "CORMP_SIGNALS", "CORMP_ROUTE", "CORMP_COMMAND",
};

static const char *const k_channel_str[CORMP_N_CHANNELS] = {
    "ego", "objects", "road", "signals", "route", "command",
};

static const char *const k_reason_str[CORMP_N_RX_REASONS] = {
    "decode", "fingerprint", "size", "count", "not_finite", "enum", "range",
    "utime", "seq", "duplicate_id", "no_ego_lane", "future", "unknown_channel",
};

const char *cormp_channel_str(int ch)
{
    return (ch >= 0 && ch < CORMP_N_CHANNELS) ? k_channel_str[ch] : "invalid";
}

const char *cormp_rx_reason_str(int r)
{
    return (r >= 0 && r < CORMP_N_RX_REASONS) ? k_reason_str[r] : "invalid";
}

size_t cormp_adapter_size(void)
{
    return sizeof(cormp_adapter_t);
}

static void copy_name(char dst[CORMP_CHANNEL_NAME_MAX], const char *src)
{
    size_t n = strlen(src);
    if (n >= CORMP_CHANNEL_NAME_MAX) {
        n = CORMP_CHANNEL_NAME_MAX - 1;
    }
    memcpy(dst, src, n);
    dst[n] = '\0';
}

void cormp_adapter_config_default(cormp_adapter_config_t *cfg)
{
    int i;
    if (cfg == NULL) {
        return;
    }
    memset(cfg, 0, sizeof *cfg);
    for (i = 0; i < CORMP_N_CHANNELS; i++) {
        copy_name(cfg->name[i], k_default_names[i]);
    }
    copy_name(cfg->out_maneuver, "CORMP_MANEUVER");
    copy_name(cfg->out_status, "CORMP_STATUS");
    cfg->stale_us[CORMP_CH_EGO] = 300000;
    cfg->stale_us[CORMP_CH_OBJECTS] = 300000;
    cfg->stale_us[CORMP_CH_ROAD] = 300000;
    cfg->stale_us[CORMP_CH_SIGNALS] = 500000;
    cfg->stale_us[CORMP_CH_ROUTE] = 0;
    cfg->stale_us[CORMP_CH_COMMAND] = 0;
    cfg->required[CORMP_CH_EGO] = 1;
    cfg->required[CORMP_CH_OBJECTS] = 1;
    cfg->required[CORMP_CH_ROAD] = 1;
    cfg->max_future_us = 1000000;
}

/* A name is good when it is non-empty and NUL-terminated inside its array. */
static int name_ok(const char name[CORMP_CHANNEL_NAME_MAX])
{
    return name[0] != '\0' && memchr(name, '\0', CORMP_CHANNEL_NAME_MAX) != NULL;
}

cormp_status_t cormp_adapter_config_validate(const cormp_adapter_config_t *cfg, const char **bad_field)
{
    static const char *const k_name_field[CORMP_N_CHANNELS] = {
        "channel_ego", "channel_objects", "channel_road",
        "channel_signals", "channel_route", "channel_command",
    };
    static const char *const k_stale_field[CORMP_N_CHANNELS] = {
        "stale_ego_ms", "stale_objects_ms", "stale_road_ms",
        "stale_signals_ms", "stale_route_ms", "stale_command_ms",
    };
    static const char *const k_req_field[CORMP_N_CHANNELS] = {
        "require_ego", "require_objects", "require_road",
        "require_signals", "require_route", "require_command",
    };
    const char *names[CORMP_N_CHANNELS + 2];
    const char *fields[CORMP_N_CHANNELS + 2];
    const char *bad = NULL;
    int i, j;

    if (cfg == NULL) {
        if (bad_field != NULL) {
            *bad_field = "cfg";
        }
        return CORMP_ERR_NULL;
    }
    for (i = 0; i < CORMP_N_CHANNELS && bad == NULL; i++) {
        if (!name_ok(cfg->name[i])) {
            bad = k_name_field[i];
        } else if (cfg->stale_us[i] < 0) {
            bad = k_stale_field[i];
        } else if (cfg->required[i] > 1) {
            bad = k_req_field[i];
        } else {
            /* this channel's settings are good */
        }
        names[i] = cfg->name[i];
        fields[i] = k_name_field[i];
    }
    if (bad == NULL && !name_ok(cfg->out_maneuver)) {
        bad = "channel_maneuver";
    }
    if (bad == NULL && !name_ok(cfg->out_status)) {
        bad = "channel_status";
    }
    if (bad == NULL && cfg->max_future_us < 0) {
        bad = "max_future_ms";
    }
    if (bad == NULL) {
        names[CORMP_N_CHANNELS] = cfg->out_maneuver;
        fields[CORMP_N_CHANNELS] = "channel_maneuver";
        names[CORMP_N_CHANNELS + 1] = cfg->out_status;
        fields[CORMP_N_CHANNELS + 1] = "channel_status";
        for (i = 0; i < CORMP_N_CHANNELS + 2 && bad == NULL; i++) {
            for (j = i + 1; j < CORMP_N_CHANNELS + 2 && bad == NULL; j++) {
                if (strcmp(names[i], names[j]) == 0) {
                    bad = fields[j];
                }
            }
        }
    }
    if (bad != NULL) {
        if (bad_field != NULL) {
            *bad_field = bad;
        }
        return CORMP_ERR_CONFIG;
    }
    return CORMP_OK;
}

cormp_status_t cormp_adapter_init(cormp_adapter_t *ad, const cormp_adapter_config_t *cfg)
{
    cormp_status_t st;
    int i;

    if (ad == NULL) {
        return CORMP_ERR_NULL;
    }
    memset(ad, 0, sizeof *ad);
    st = cormp_adapter_config_validate(cfg, NULL);
    if (st == CORMP_OK) {
        ad->cfg = *cfg;
    } else {
        cormp_adapter_config_default(&ad->cfg);
    }
    for (i = 0; i < CORMP_N_CHANNELS; i++) {
        ad->ch[i].last_reason = -1;
    }
    ad->route.valid = 0;
    return st;
}

int cormp_adapter_channel_of(const cormp_adapter_t *ad, const char *channel_name)
{
    int i;
    if (ad == NULL || channel_name == NULL) {
        return -1;
    }
    for (i = 0; i < CORMP_N_CHANNELS; i++) {
        if (strncmp(ad->cfg.name[i], channel_name, CORMP_CHANNEL_NAME_MAX) == 0) {
            return i;
        }
    }
    return -1;
}

/* ---- conversion of a message element into the core's element ---- */

static void conv_ego(const cormp_ego_msg_t *m, cormp_ego_t *d)
{
    memset(d, 0, sizeof *d);
    d->speed_mps = m->speed_mps;
    d->accel_mps2 = m->accel_mps2;
    d->yaw_rate_rps = m->yaw_rate_rps;
    d->lat_offset_m = m->lat_offset_m;
    d->heading_rad = m->heading_rad;
    d->length_m = m->length_m;
    d->width_m = m->width_m;
}

static void conv_object(const cormp_object_msg_t *o, cormp_object_t *d)
{
    memset(d, 0, sizeof *d);
    d->id = (uint32_t)o->id;
    d->cls = (uint8_t)o->cls;
    d->x_m = o->x_m;
    d->y_m = o->y_m;
    d->heading_rad = o->heading_rad;
    d->vx_mps = o->vx_mps;
    d->vy_mps = o->vy_mps;
    d->length_m = o->length_m;
    d->width_m = o->width_m;
    d->exist_prob = o->exist_prob;
    d->pos_std_m = o->pos_std_m;
}

static void conv_lane(const cormp_lane_msg_t *l, cormp_lane_t *d)
{
    int k;
    memset(d, 0, sizeof *d);
    d->id = l->id;
    d->rel_index = l->rel_index;
    for (k = 0; k < 4; k++) {
        d->c[k] = l->c[k];
    }
    d->x_start_m = l->x_start_m;
    d->x_end_m = l->x_end_m;
    d->width_m = l->width_m;
    d->mark_left = (uint8_t)l->mark_left;
    d->mark_right = (uint8_t)l->mark_right;
    d->speed_limit_mps = l->speed_limit_mps;
    d->type = (uint8_t)l->type;
    d->restricted = (uint8_t)l->restricted;
}

static void conv_light(const cormp_light_msg_t *m, cormp_light_t *d)
{
    memset(d, 0, sizeof *d);
    d->lane_id = m->lane_id;
    d->state = (uint8_t)m->state;
    d->stop_line_x_m = m->stop_line_x_m;
}

static void conv_crosswalk(const cormp_crosswalk_msg_t *m, cormp_crosswalk_t *d)
{
    memset(d, 0, sizeof *d);
    d->x_near_m = m->x_near_m;
    d->x_far_m = m->x_far_m;
    d->y_right_m = m->y_right_m;
    d->y_left_m = m->y_left_m;
}

/* The reason for a status of the core's per-element checks. */
static int core_reason(cormp_status_t st)
{
    switch (st) {
    case CORMP_OK:
        return -1; /* RX_OK */
    case CORMP_ERR_NOT_FINITE:
        return CORMP_RX_NOT_FINITE;
    case CORMP_ERR_ENUM:
        return CORMP_RX_ENUM;
    default:
        return CORMP_RX_RANGE;
    }
}

/* ---- validation helpers: each returns a cormp_rx_reason_t, or -1 if fine ---- */

#define RX_OK (-1)

static int finite_all(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static int check_ego(const cormp_ego_msg_t *m)
{
    const double v[] = {m->speed_mps, m->accel_mps2, m->yaw_rate_rps, m->lat_offset_m, m->heading_rad,
                        m->length_m, m->width_m, m->odom_x_m, m->odom_y_m, m->odom_yaw_rad};
    if (!finite_all(v, (int)(sizeof v / sizeof v[0]))) {
        return CORMP_RX_NOT_FINITE;
    }
    if (m->speed_mps < 0.0 || m->speed_mps > CORMP_EGO_SPEED_MAX_MPS || m->length_m <= 0.0 ||
        m->length_m > CORMP_EGO_LENGTH_MAX_M || m->width_m <= 0.0 || m->width_m > CORMP_EGO_WIDTH_MAX_M ||
        fabs(m->heading_rad) > CORMP_EGO_HEADING_MAX_RAD || fabs(m->accel_mps2) > CORMP_EGO_ACCEL_MAX_MPS2 ||
        fabs(m->lat_offset_m) > CORMP_EGO_LAT_OFFSET_MAX_M) {
        return CORMP_RX_RANGE;
    }
    {
        cormp_ego_t e;
        conv_ego(m, &e);
        return core_reason(cormp_ego_check(&e));
    }
}

/* Checks one object; a good one is left converted in *d. The core's check
 * of the converted object is the whole check (the same bounds, and the
 * reasons in the order used here: not finite, then enum, then range; a
 * negative class converts to one >= 128), but for the one bound the
 * conversion hides, a negative id: objects come 32 or more a message, so
 * they are not checked twice over. */
static int check_object(const cormp_object_msg_t *o, cormp_object_t *d)
{
    int r;
    conv_object(o, d);
    r = core_reason(cormp_object_check(d));
    return r == RX_OK && o->id < 0 ? CORMP_RX_RANGE : r;
}

/* Slots of the id set below: a power of two, twice the capacity, so a
 * probe always ends at a free slot well before it has seen them all. */
#define ID_SET_SLOTS (2 * CORMP_MAX_OBJECTS)

/* Whether two of the n ids (each >= 0, n <= CORMP_MAX_OBJECTS) are equal:
 * an open-addressing set, one pass instead of comparing every pair. */
static int has_duplicate_id(const cormp_object_msg_t *obj, int n)
{
    int32_t slot[ID_SET_SLOTS];
    int i, probe;
    for (i = 0; i < ID_SET_SLOTS; i++) {
        slot[i] = -1;
    }
    for (i = 0; i < n; i++) {
        int32_t id = obj[i].id;
        /* multiplicative hashing (2^32 / phi): middle bits of the product */
        uint32_t h = (((uint32_t)id * 2654435761u) >> 16) & (ID_SET_SLOTS - 1u);
        for (probe = 0; probe < ID_SET_SLOTS; probe++) {
            if (slot[h] < 0) {
                slot[h] = id;
                break;
            }
            if (slot[h] == id) {
                return 1;
            }
            h = (h + 1u) & (ID_SET_SLOTS - 1u);
        }
    }
    return 0;
}

/* The objects are converted into conv[] on the way (the core's own check
 * needs them so), and an accepted list is taken from there. */
static int check_objects(const cormp_objects_msg_t *m, cormp_object_t conv[CORMP_MAX_OBJECTS])
{
    int i, r;
    for (i = 0; i < m->n_obj; i++) {
        r = check_object(&m->obj[i], &conv[i]);
        if (r != RX_OK) {
            return r;
        }
    }
    return has_duplicate_id(m->obj, m->n_obj) ? CORMP_RX_DUPLICATE_ID : RX_OK;
}

static int check_lane(const cormp_lane_msg_t *l)
{
    const double v[] = {l->c[0], l->c[1], l->c[2], l->c[3], l->x_start_m, l->x_end_m, l->width_m,
                        l->speed_limit_mps};
    if (!finite_all(v, (int)(sizeof v / sizeof v[0]))) {
        return CORMP_RX_NOT_FINITE;
    }
    if (l->mark_left < 0 || l->mark_left >= CORMP_MARK_COUNT || l->mark_right < 0 ||
        l->mark_right >= CORMP_MARK_COUNT || l->type < 0 || l->type >= CORMP_LANE_TYPE_COUNT ||
        l->restricted < 0 || l->restricted > 1) {
        return CORMP_RX_ENUM;
    }
    if (l->width_m < CORMP_LANE_WIDTH_MIN_M || l->width_m > CORMP_LANE_WIDTH_MAX_M ||
        l->speed_limit_mps < CORMP_SPEED_LIMIT_MIN_MPS || l->speed_limit_mps > CORMP_SPEED_LIMIT_MAX_MPS ||
        !(l->x_start_m < l->x_end_m) || fabs(l->x_start_m) > CORMP_COORD_MAX_M || fabs(l->x_end_m) > CORMP_COORD_MAX_M ||
        fabs(l->c[0]) > CORMP_LANE_C0_MAX || fabs(l->c[1]) > CORMP_LANE_C1_MAX || fabs(l->c[2]) > CORMP_LANE_C2_MAX ||
        fabs(l->c[3]) > CORMP_LANE_C3_MAX || l->rel_index < -CORMP_MAX_LANES || l->rel_index > CORMP_MAX_LANES) {
        return CORMP_RX_RANGE;
    }
    {
        cormp_lane_t d;
        conv_lane(l, &d);
        return core_reason(cormp_lane_check(&d));
    }
}

static int check_road(const cormp_road_msg_t *m)
{
    int i, j, r, ego_lanes = 0;
    for (i = 0; i < m->n_lane; i++) {
        r = check_lane(&m->lane[i]);
        if (r != RX_OK) {
            return r;
        }
    }
    for (i = 0; i < m->n_lane; i++) {
        for (j = i + 1; j < m->n_lane; j++) {
            if (m->lane[i].id == m->lane[j].id || m->lane[i].rel_index == m->lane[j].rel_index) {
                return CORMP_RX_DUPLICATE_ID;
            }
        }
        if (m->lane[i].rel_index == 0) {
            ego_lanes++;
        }
    }
    return ego_lanes == 1 ? RX_OK : CORMP_RX_NO_EGO_LANE;
}

static int check_signals(const cormp_signals_msg_t *m)
{
    int i;
    for (i = 0; i < m->n_light; i++) {
        if (!isfinite(m->light[i].stop_line_x_m)) {
            return CORMP_RX_NOT_FINITE;
        }
        if (m->light[i].state < 0 || m->light[i].state >= CORMP_LIGHT_COUNT) {
            return CORMP_RX_ENUM;
        }
        if (fabs(m->light[i].stop_line_x_m) > CORMP_COORD_MAX_M) {
            return CORMP_RX_RANGE;
        }
        {
            cormp_light_t d;
            int r;
            conv_light(&m->light[i], &d);
            r = core_reason(cormp_light_check(&d));
            if (r != RX_OK) {
                return r;
            }
        }
    }
    for (i = 0; i < m->n_crosswalk; i++) {
        const cormp_crosswalk_msg_t *c = &m->crosswalk[i];
        const double v[] = {c->x_near_m, c->x_far_m, c->y_right_m, c->y_left_m};
        if (!finite_all(v, 4)) {
            return CORMP_RX_NOT_FINITE;
        }
        if (!(c->x_near_m < c->x_far_m) || !(c->y_right_m < c->y_left_m) || fabs(c->x_near_m) > CORMP_COORD_MAX_M ||
            fabs(c->x_far_m) > CORMP_COORD_MAX_M || fabs(c->y_right_m) > CORMP_COORD_MAX_M ||
            fabs(c->y_left_m) > CORMP_COORD_MAX_M) {
            return CORMP_RX_RANGE;
        }
        {
            cormp_crosswalk_t d;
            int r;
            conv_crosswalk(c, &d);
            r = core_reason(cormp_crosswalk_check(&d));
            if (r != RX_OK) {
                return r;
            }
        }
    }
    return RX_OK;
}

static int check_route(const cormp_route_msg_t *m)
{
    if (!isfinite(m->dist_to_required_m)) {
        return CORMP_RX_NOT_FINITE;
    }
    if (m->valid < 0 || m->valid > 1) {
        return CORMP_RX_ENUM;
    }
    if (m->dist_to_required_m < 0.0 || m->ap_lane_rel < -CORMP_MAX_LANES || m->ap_lane_rel > CORMP_MAX_LANES) {
        return CORMP_RX_RANGE;
    }
    return RX_OK;
}

static int check_command(const cormp_command_msg_t *m)
{
    int i, seen = 0;
    if (m->engage < -1 || m->engage > 1 || m->profile < -1 || m->profile >= CORMP_PROFILE_COUNT) {
        return CORMP_RX_ENUM;
    }
    if (m->profile == CORMP_PROFILE_CUSTOM) {
        /* rank must be a permutation of 1..6 */
        for (i = 0; i < CORMP_N_RESOURCES; i++) {
            if (m->rank[i] < 1 || m->rank[i] > CORMP_N_RESOURCES) {
                return CORMP_RX_RANGE;
            }
            seen |= 1 << (m->rank[i] - 1);
        }
        if (seen != (1 << CORMP_N_RESOURCES) - 1) {
            return CORMP_RX_RANGE;
        }
    }
    return RX_OK;
}

/* ---- conversion of an accepted message into the latest copy ---- */

static void take_ego(cormp_adapter_t *ad, const cormp_ego_msg_t *m)
{
    conv_ego(m, &ad->ego);
    ad->odom_x_m = m->odom_x_m;
    ad->odom_y_m = m->odom_y_m;
    ad->odom_yaw_rad = m->odom_yaw_rad;
}

/* The object and lane slots from n_obj / n_lane on are kept zero (from
 * init on), so the world gets only the used ones copied: a new list clears
 * the slots the previous one used beyond it, not the whole array. */
static void take_objects(cormp_adapter_t *ad, const cormp_objects_msg_t *m)
{
    /* converted by check_objects */
    memcpy(ad->obj, ad->obj_in, (size_t)m->n_obj * sizeof ad->obj[0]);
    if (ad->n_obj > m->n_obj) {
        memset(&ad->obj[m->n_obj], 0, (size_t)(ad->n_obj - m->n_obj) * sizeof ad->obj[0]);
    }
    ad->n_obj = (uint16_t)m->n_obj;
}

static void take_road(cormp_adapter_t *ad, const cormp_road_msg_t *m)
{
    int i;
    for (i = 0; i < m->n_lane; i++) {
        conv_lane(&m->lane[i], &ad->lane[i]);
    }
    if (ad->n_lane > m->n_lane) {
        memset(&ad->lane[m->n_lane], 0, (size_t)(ad->n_lane - m->n_lane) * sizeof ad->lane[0]);
    }
    ad->n_lane = (uint16_t)m->n_lane;
}

static void take_signals(cormp_adapter_t *ad, const cormp_signals_msg_t *m)
{
    int i;
    memset(ad->light, 0, sizeof ad->light);
    memset(ad->crosswalk, 0, sizeof ad->crosswalk);
    for (i = 0; i < m->n_light; i++) {
        conv_light(&m->light[i], &ad->light[i]);
    }
    for (i = 0; i < m->n_crosswalk; i++) {
        conv_crosswalk(&m->crosswalk[i], &ad->crosswalk[i]);
    }
    ad->n_light = (uint16_t)m->n_light;
    ad->n_crosswalk = (uint16_t)m->n_crosswalk;
}

static void take_route(cormp_adapter_t *ad, const cormp_route_msg_t *m)
{
    ad->route.valid = (uint8_t)m->valid;
    ad->route.ap_lane_rel = m->ap_lane_rel;
    ad->route.dist_to_required_m = m->dist_to_required_m;
}

static void take_command(cormp_adapter_t *ad, const cormp_command_msg_t *m)
{
    int i;
    memset(&ad->cmd, 0, sizeof ad->cmd);
    ad->cmd.utime_us = m->utime;
    ad->cmd.engage = m->engage;
    ad->cmd.profile = m->profile;
    if (m->profile == CORMP_PROFILE_CUSTOM) {
        for (i = 0; i < CORMP_N_RESOURCES; i++) {
            ad->cmd.rank[i] = (uint8_t)m->rank[i];
        }
    }
    ad->cmd_pending = 1;
}

/* ---- handle ---- */

static cormp_status_t reason_status(int reason)
{
    switch (reason) {
    case CORMP_RX_DECODE:
    case CORMP_RX_FINGERPRINT:
    case CORMP_RX_SIZE:
        return CORMP_ERR_DECODE;
    case CORMP_RX_COUNT:
        return CORMP_ERR_CAPACITY;
    case CORMP_RX_NOT_FINITE:
        return CORMP_ERR_NOT_FINITE;
    case CORMP_RX_ENUM:
        return CORMP_ERR_ENUM;
    case CORMP_RX_UTIME:
    case CORMP_RX_FUTURE:
        return CORMP_ERR_TIME;
    case CORMP_RX_SEQ:
        return CORMP_ERR_SEQUENCE;
    case CORMP_RX_DUPLICATE_ID:
        return CORMP_ERR_DUPLICATE;
    case CORMP_RX_NO_EGO_LANE:
        return CORMP_ERR_NO_EGO_LANE;
    default:
        return CORMP_ERR_RANGE;
    }
}

static int64_t be64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; i++) {
        v = (v << 8) | p[i];
    }
    return (int64_t)v;
}

/* Fingerprint and decode of channel ch into the scratch union; the utime,
 * seq and count(s) of the decoded message are returned through the
 * pointers. Returns a reason or RX_OK. */
static int decode_channel(cormp_adapter_t *ad, int ch, const void *data, int len, int64_t *utime, int64_t *seq,
                          int *count_bad)
{
    int64_t want, got = be64((const uint8_t *)data);
    int n = -1;

    *count_bad = 0;
    switch (ch) {
    case CORMP_CH_EGO:
        want = __cormp_ego_msg_t_get_hash();
        break;
    case CORMP_CH_OBJECTS:
        want = __cormp_objects_msg_t_get_hash();
        break;
    case CORMP_CH_ROAD:
        want = __cormp_road_msg_t_get_hash();
        break;
    case CORMP_CH_SIGNALS:
        want = __cormp_signals_msg_t_get_hash();
        break;
    case CORMP_CH_ROUTE:
        want = __cormp_route_msg_t_get_hash();
        break;
    default:
        want = __cormp_command_msg_t_get_hash();
        break;
    }
    if (got != want) {
        return CORMP_RX_FINGERPRINT;
    }
    switch (ch) {
    case CORMP_CH_EGO:
        n = cormp_ego_msg_t_decode(data, 0, len, &ad->scratch.ego);
        *utime = ad->scratch.ego.utime;
        *seq = ad->scratch.ego.seq;
        break;
    case CORMP_CH_OBJECTS:
        n = cormp_objects_msg_t_decode(data, 0, len, &ad->scratch.objects);
        *utime = ad->scratch.objects.utime;
        *seq = ad->scratch.objects.seq;
        *count_bad = ad->scratch.objects.n_obj < 0 || ad->scratch.objects.n_obj > CORMP_MAX_OBJECTS;
        break;
    case CORMP_CH_ROAD:
        n = cormp_road_msg_t_decode(data, 0, len, &ad->scratch.road);
        *utime = ad->scratch.road.utime;
        *seq = ad->scratch.road.seq;
        *count_bad = ad->scratch.road.n_lane < 0 || ad->scratch.road.n_lane > CORMP_MAX_LANES;
        break;
    case CORMP_CH_SIGNALS:
        n = cormp_signals_msg_t_decode(data, 0, len, &ad->scratch.signals);
        *utime = ad->scratch.signals.utime;
        *seq = ad->scratch.signals.seq;
        *count_bad = ad->scratch.signals.n_light < 0 || ad->scratch.signals.n_light > CORMP_MAX_LIGHTS ||
                     ad->scratch.signals.n_crosswalk < 0 ||
                     ad->scratch.signals.n_crosswalk > CORMP_MAX_CROSSWALKS;
        break;
    case CORMP_CH_ROUTE:
        n = cormp_route_msg_t_decode(data, 0, len, &ad->scratch.route);
        *utime = ad->scratch.route.utime;
        *seq = ad->scratch.route.seq;
        break;
    default:
        n = cormp_command_msg_t_decode(data, 0, len, &ad->scratch.command);
        *utime = ad->scratch.command.utime;
        *seq = ad->scratch.command.seq;
        break;
    }
    if (n < 0) {
        return CORMP_RX_DECODE;
    }
    if (n != len) {
        return CORMP_RX_SIZE;
    }
    return RX_OK;
}

static int check_content(cormp_adapter_t *ad, int ch)
{
    switch (ch) {
    case CORMP_CH_EGO:
        return check_ego(&ad->scratch.ego);
    case CORMP_CH_OBJECTS:
        return check_objects(&ad->scratch.objects, ad->obj_in);
    case CORMP_CH_ROAD:
        return check_road(&ad->scratch.road);
    case CORMP_CH_SIGNALS:
        return check_signals(&ad->scratch.signals);
    case CORMP_CH_ROUTE:
        return check_route(&ad->scratch.route);
    default:
        return check_command(&ad->scratch.command);
    }
}

static void take_content(cormp_adapter_t *ad, int ch)
{
    switch (ch) {
    case CORMP_CH_EGO:
        take_ego(ad, &ad->scratch.ego);
        break;
    case CORMP_CH_OBJECTS:
        take_objects(ad, &ad->scratch.objects);
        break;
    case CORMP_CH_ROAD:
        take_road(ad, &ad->scratch.road);
        break;
    case CORMP_CH_SIGNALS:
        take_signals(ad, &ad->scratch.signals);
        break;
    case CORMP_CH_ROUTE:
        take_route(ad, &ad->scratch.route);
        break;
    default:
        take_command(ad, &ad->scratch.command);
        break;
    }
}

/* a - b without signed overflow: saturates at INT64_MAX / INT64_MIN. */
static int64_t sat_sub(int64_t a, int64_t b)
{
    if (b < 0 && a > INT64_MAX + b) {
        return INT64_MAX;
    }
    if (b > 0 && a < INT64_MIN + b) {
        return INT64_MIN;
    }
    return a - b;
}

/* Age of the channel's latest accepted message at now_us (saturating). */
static int64_t channel_age(const cormp_adapter_channel_t *c, int64_t now_us)
{
    return sat_sub(now_us, c->utime_us);
}

/* The channel's latest accepted message is older than its staleness limit
 * (a channel without a limit never goes stale), or so far in the future of
 * now_us (the clock went back) that its age means nothing: that is stale
 * too, never fresh for ever. */
static int channel_stale(const cormp_adapter_t *ad, int ch, int64_t now_us)
{
    const cormp_adapter_channel_t *c = &ad->ch[ch];
    int64_t lim = ad->cfg.stale_us[ch];
    int64_t age;
    if (!c->have) {
        return 1;
    }
    if (lim <= 0) {
        return 0;
    }
    age = channel_age(c, now_us);
    return age > lim || age < -ad->cfg.max_future_us;
}

static int64_t restart_gap_us(const cormp_adapter_t *ad, int ch)
{
    return ad->cfg.stale_us[ch] > 0 ? ad->cfg.stale_us[ch] : 1000000;
}

static int classify(cormp_adapter_t *ad, int ch, const void *data, int len, int64_t now_us)
{
    const cormp_adapter_channel_t *c = &ad->ch[ch];
    int64_t utime = 0, seq = 0;
    int count_bad = 0;
    int r;

    if (data == NULL || len < 8) {
        return CORMP_RX_DECODE;
    }
    if (len > CORMP_MSG_MAX_BYTES) {
        return CORMP_RX_SIZE;
    }
    r = decode_channel(ad, ch, data, len, &utime, &seq, &count_bad);
    if (r != RX_OK) {
        return r;
    }
    if (count_bad) {
        return CORMP_RX_COUNT;
    }
    /* LCM utimes are microseconds since the epoch: zero (unset) or negative
     * is no time at all, and would give an age that means nothing */
    if (utime <= 0) {
        return CORMP_RX_UTIME;
    }
    if (sat_sub(utime, now_us) > ad->cfg.max_future_us) {
        return CORMP_RX_FUTURE;
    }
    if (c->have && utime <= c->utime_us) {
        return CORMP_RX_UTIME;
    }
    /* A publisher that restarted counts from the beginning again; accept
     * that once its channel has been silent for its staleness limit (1 s
     * for a channel without one), never while it is fresh. */
    if (c->have && seq <= c->seq && channel_age(c, now_us) <= restart_gap_us(ad, ch)) {
        return CORMP_RX_SEQ;
    }
    return check_content(ad, ch);
}

cormp_status_t cormp_adapter_handle(cormp_adapter_t *ad, int ch, const void *data, int len, int64_t now_us)
{
    cormp_adapter_channel_t *c;
    int r;

    if (ad == NULL) {
        return CORMP_ERR_NULL;
    }
    if (ch < 0 || ch >= CORMP_N_CHANNELS) {
        ad->unknown_channel++;
        return CORMP_ERR_RANGE;
    }
    c = &ad->ch[ch];
    c->received++;
    r = classify(ad, ch, data, len, now_us);
    if (r != RX_OK) {
        c->rejected[r]++;
        c->last_reason = (int8_t)r;
        /* An old or repeated message leaves the latest accepted one the
         * newest data there is; anything else means the newest is bad. */
        if (r != CORMP_RX_UTIME && r != CORMP_RX_SEQ) {
            c->invalid = 1;
        }
        return reason_status(r);
    }
    take_content(ad, ch);
    c->accepted++;
    c->have = 1;
    c->invalid = 0;
    /* utime/seq of the message just decoded (still in scratch) */
    switch (ch) {
    case CORMP_CH_EGO:
        c->utime_us = ad->scratch.ego.utime;
        c->seq = ad->scratch.ego.seq;
        break;
    case CORMP_CH_OBJECTS:
        c->utime_us = ad->scratch.objects.utime;
        c->seq = ad->scratch.objects.seq;
        break;
    case CORMP_CH_ROAD:
        c->utime_us = ad->scratch.road.utime;
        c->seq = ad->scratch.road.seq;
        break;
    case CORMP_CH_SIGNALS:
        c->utime_us = ad->scratch.signals.utime;
        c->seq = ad->scratch.signals.seq;
        break;
    case CORMP_CH_ROUTE:
        c->utime_us = ad->scratch.route.utime;
        c->seq = ad->scratch.route.seq;
        break;
    default:
        c->utime_us = ad->scratch.command.utime;
        c->seq = ad->scratch.command.seq;
        break;
    }
    return CORMP_OK;
}

/* ---- world ---- */

cormp_status_t cormp_adapter_build_world(const cormp_adapter_t *ad, int64_t now_us, cormp_world_t *world,
                                         uint8_t *stale_mask, int64_t age_us[CORMP_N_CHANNELS])
{
    cormp_status_t st = CORMP_OK;
    uint8_t mask = 0;
    int use[CORMP_N_CHANNELS];
    int ch;

    if (ad == NULL || world == NULL) {
        return CORMP_ERR_NULL;
    }
    memset(world, 0, sizeof *world);
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        const cormp_adapter_channel_t *c = &ad->ch[ch];
        int stale = channel_stale(ad, ch, now_us);
        if (age_us != NULL) {
            age_us[ch] = c->have ? channel_age(c, now_us) : -1;
        }
        if (ad->cfg.stale_us[ch] > 0 && stale) {
            mask = (uint8_t)(mask | (1u << ch));
        }
        use[ch] = c->have && !stale;
        if (ad->cfg.required[ch]) {
            /* The worst problem wins: never received, then stale, then invalid. */
            if (!c->have) {
                st = CORMP_ERR_MISSING;
            } else if (stale && st != CORMP_ERR_MISSING) {
                st = CORMP_ERR_STALE;
            } else if (c->invalid && st == CORMP_OK) {
                st = reason_status(c->last_reason);
            } else {
                /* usable, or a worse problem of another channel already won */
            }
        }
    }
    if (stale_mask != NULL) {
        *stale_mask = mask;
    }

    if (use[CORMP_CH_EGO]) {
        world->ego = ad->ego;
    }
    /* The unused slots are zero in the adapter (take_objects, take_road)
     * as in the zeroed world: only the used ones are copied. */
    if (use[CORMP_CH_OBJECTS]) {
        memcpy(world->obj, ad->obj, (size_t)ad->n_obj * sizeof world->obj[0]);
        world->n_obj = ad->n_obj;
    }
    if (use[CORMP_CH_ROAD]) {
        memcpy(world->lane, ad->lane, (size_t)ad->n_lane * sizeof world->lane[0]);
        world->n_lane = ad->n_lane;
    }
    if (use[CORMP_CH_SIGNALS]) {
        memcpy(world->light, ad->light, sizeof world->light);
        world->n_light = ad->n_light;
        memcpy(world->crosswalk, ad->crosswalk, sizeof world->crosswalk);
        world->n_crosswalk = ad->n_crosswalk;
    }
    if (use[CORMP_CH_ROUTE]) {
        world->route = ad->route;
    } else {
        world->route.valid = 0;
    }
    if (ad->ch[CORMP_CH_OBJECTS].have) {
        world->utime_us = ad->ch[CORMP_CH_OBJECTS].utime_us;
    } else if (ad->ch[CORMP_CH_EGO].have) {
        world->utime_us = ad->ch[CORMP_CH_EGO].utime_us;
    } else {
        world->utime_us = now_us;
    }
    return st;
}

uint8_t cormp_adapter_fallback_of(cormp_status_t build_status)
{
    if (build_status == CORMP_OK) {
        return CORMP_FB_NONE;
    }
    if (build_status == CORMP_ERR_MISSING || build_status == CORMP_ERR_STALE) {
        return CORMP_FB_STALE_INPUT;
    }
    return CORMP_FB_INVALID_INPUT;
}

int cormp_adapter_take_command(cormp_adapter_t *ad, cormp_adapter_command_t *cmd)
{
    if (ad == NULL || !ad->cmd_pending) {
        return 0;
    }
    if (cmd != NULL) {
        *cmd = ad->cmd;
    }
    ad->cmd_pending = 0;
    return 1;
}

/* ---- outputs ---- */

static int8_t i8(int v)
{
    return (int8_t)(v < -128 ? -128 : (v > 127 ? 127 : v));
}

int cormp_adapter_encode_maneuver(cormp_adapter_t *ad, const cormp_output_t *out,
                                  const cormp_maneuver_meta_t *meta, void *buf, int cap)
{
    cormp_maneuver_msg_t *m;
    int i, k, n;

    if (ad == NULL || out == NULL || meta == NULL || buf == NULL) {
        return CORMP_ERR_NULL;
    }
    m = &ad->scratch.maneuver;
    memset(m, 0, sizeof *m);
    m->utime = meta->now_us;
    m->seq = ++ad->tx_seq_maneuver;
    m->cycle = (int64_t)out->cycle;
    m->world_utime = out->world_utime_us;
    m->status = out->status;
    m->maneuver = i8(out->maneuver);
    m->fallback = i8(out->fallback);
    m->stale_mask = i8(meta->stale_mask);
    m->engaged = i8(meta->engaged);
    m->lat_mode = i8(out->lat_mode);
    m->target_lane_rel = out->target_lane_rel;
    m->target_lane_id = out->target_lane_id;
    m->target_speed_mps = out->target_speed_mps;
    m->accel_cmd_mps2 = out->accel_cmd_mps2;
    m->margin = out->margin;
    m->runner_up = out->runner_up;
    m->ap_lane_rel = out->ap_lane_rel;
    m->profile = i8(out->profile);
    for (i = 0; i < CORMP_N_RESOURCES; i++) {
        m->weights[i] = out->weights[i];
    }
    m->n_interacting = (int16_t)(out->n_interacting > INT16_MAX ? INT16_MAX : out->n_interacting);
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        const cormp_eval_t *e = &out->eval[i];
        cormp_maneuver_eval_msg_t *d = &m->eval[i];
        d->feasible = i8(e->feasible);
        d->reject = i8(e->reject);
        for (k = 0; k < CORMP_N_RESOURCES; k++) {
            d->mu[k] = e->mu[k];
            d->state[k] = i8(e->state[k]);
        }
        d->value = e->value;
        d->ttc_min_s = e->ttc_min_s;
        d->min_gap_m = e->min_gap_m;
        d->target_speed_mps = e->target_speed_mps;
        d->accel_mps2 = e->accel_mps2;
        d->target_lane_rel = e->target_lane_rel;
        for (k = 0; k < CORMP_BEZIER_POINTS; k++) {
            d->ctrl_x_m[k] = e->ctrl_x_m[k];
            d->ctrl_y_m[k] = e->ctrl_y_m[k];
        }
    }
    for (i = 0; i < CORMP_N_CHANNELS; i++) {
        m->input_age_us[i] = meta->age_us[i];
    }
    m->compute_us = meta->compute_us;
    n = cormp_maneuver_msg_t_encoded_size(m);
    if (cap < n) {
        return CORMP_ERR_CAPACITY;
    }
    return cormp_maneuver_msg_t_encode(buf, 0, cap, m);
}

uint64_t cormp_adapter_received(const cormp_adapter_t *ad, int ch)
{
    if (ad == NULL || ch < 0 || ch >= CORMP_N_CHANNELS) {
        return 0;
    }
    return ad->ch[ch].received;
}

uint64_t cormp_adapter_rejected(const cormp_adapter_t *ad, int ch, int reason)
{
    uint64_t sum = 0;
    int r;
    if (ad == NULL || ch < 0 || ch >= CORMP_N_CHANNELS || reason >= CORMP_N_RX_REASONS) {
        return 0;
    }
    if (reason >= 0) {
        return ad->ch[ch].rejected[reason];
    }
    for (r = 0; r < CORMP_N_RX_REASONS; r++) {
        sum += ad->ch[ch].rejected[r];
    }
    return sum;
}

static int64_t clamp_i64(uint64_t v)
{
    return v > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)v;
}

int cormp_adapter_encode_status(cormp_adapter_t *ad, const cormp_status_info_t *info, void *buf, int cap)
{
    cormp_status_msg_t *m;
    int ch, r, n;

    if (ad == NULL || info == NULL || buf == NULL) {
        return CORMP_ERR_NULL;
    }
    m = &ad->scratch.status;
    memset(m, 0, sizeof *m);
    m->utime = info->now_us;
    m->seq = ++ad->tx_seq_status;
    m->health = i8(info->health);
    m->engaged = i8(info->engaged);
    m->profile = i8(info->profile);
    m->last_fallback = i8(info->last_fallback);
    m->cycles = info->cycles;
    m->fallbacks = info->fallbacks;
    m->overruns = info->overruns;
    for (ch = 0; ch < CORMP_N_CHANNELS; ch++) {
        m->received[ch] = clamp_i64(ad->ch[ch].received);
        m->rejected[ch] = clamp_i64(cormp_adapter_rejected(ad, ch, -1));
        for (r = 0; r < CORMP_N_RX_REASONS && r < CORMP_STATUS_MSG_T_N_REASONS; r++) {
            m->rejected_by_reason[ch][r] = clamp_i64(ad->ch[ch].rejected[r]);
        }
    }
    m->stale_mask = i8(info->stale_mask);
    m->cycle_us_min = info->cycle_us_min;
    m->cycle_us_median = info->cycle_us_median;
    m->cycle_us_max = info->cycle_us_max;
    n = cormp_status_msg_t_encoded_size(m);
    if (cap < n) {
        return CORMP_ERR_CAPACITY;
    }
    return cormp_status_msg_t_encode(buf, 0, cap, m);
}

static cormp_status_t decode_checked(int len, int n_decoded)
{
    if (n_decoded < 0) {
        return CORMP_ERR_DECODE;
    }
    return n_decoded == len ? CORMP_OK : CORMP_ERR_DECODE;
}

cormp_status_t cormp_adapter_decode_maneuver(const void *data, int len, cormp_maneuver_msg_t *msg)
{
    if (data == NULL || msg == NULL) {
        return CORMP_ERR_NULL;
    }
    if (len < 8 || len > CORMP_MSG_MAX_BYTES || be64((const uint8_t *)data) != __cormp_maneuver_msg_t_get_hash()) {
        return CORMP_ERR_DECODE;
    }
    return decode_checked(len, cormp_maneuver_msg_t_decode(data, 0, len, msg));
}

cormp_status_t cormp_adapter_decode_status(const void *data, int len, cormp_status_msg_t *msg)
{
    if (data == NULL || msg == NULL) {
        return CORMP_ERR_NULL;
    }
    if (len < 8 || len > CORMP_MSG_MAX_BYTES || be64((const uint8_t *)data) != __cormp_status_msg_t_get_hash()) {
        return CORMP_ERR_DECODE;
    }
    return decode_checked(len, cormp_status_msg_t_decode(data, 0, len, msg));
}

static uint8_t u8(int v)
{
    return (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
}

void cormp_adapter_maneuver_to_output(const cormp_maneuver_msg_t *m, cormp_output_t *out)
{
    int i, k;
    if (m == NULL || out == NULL) {
        return;
    }
    memset(out, 0, sizeof *out);
    out->cycle = m->cycle < 0 ? 0 : (uint64_t)m->cycle;
    out->now_us = m->utime;
    out->world_utime_us = m->world_utime;
    out->status = m->status;
    out->maneuver = u8(m->maneuver);
    out->fallback = u8(m->fallback);
    out->lat_mode = u8(m->lat_mode);
    out->target_lane_rel = m->target_lane_rel;
    out->target_lane_id = m->target_lane_id;
    out->target_speed_mps = m->target_speed_mps;
    out->accel_cmd_mps2 = m->accel_cmd_mps2;
    out->margin = m->margin;
    out->runner_up = m->runner_up;
    out->ap_lane_rel = m->ap_lane_rel;
    out->profile = u8(m->profile);
    for (i = 0; i < CORMP_N_RESOURCES; i++) {
        out->weights[i] = m->weights[i];
    }
    out->n_interacting = m->n_interacting < 0 ? 0 : (uint16_t)m->n_interacting;
    for (i = 0; i < CORMP_N_MANEUVERS; i++) {
        const cormp_maneuver_eval_msg_t *e = &m->eval[i];
        cormp_eval_t *d = &out->eval[i];
        d->feasible = u8(e->feasible);
        d->reject = u8(e->reject);
        for (k = 0; k < CORMP_N_RESOURCES; k++) {
            d->mu[k] = e->mu[k];
            d->state[k] = u8(e->state[k]);
        }
        d->value = e->value;
        d->ttc_min_s = e->ttc_min_s;
        d->min_gap_m = e->min_gap_m;
        d->target_speed_mps = e->target_speed_mps;
        d->accel_mps2 = e->accel_mps2;
        d->target_lane_rel = e->target_lane_rel;
        for (k = 0; k < CORMP_BEZIER_POINTS; k++) {
            d->ctrl_x_m[k] = e->ctrl_x_m[k];
            d->ctrl_y_m[k] = e->ctrl_y_m[k];
        }
    }
}
