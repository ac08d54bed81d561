/* SPDX-License-Identifier: Apache-2.0 */
/* The device configuration file: its schema over a strict YAML document, and
 * its canonical writer. */
#include "firmware/host/device_config.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/device.h"
#include "firmware/host/file_read.h"
#include "firmware/profile_bin.h"

#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define DEG     (M_PI / 180.0)
#define HINT    "if you edited the file by hand, check it and run `ankle-fw config sign FILE`"

/* ---- defaults ------------------------------------------------------------------- */

static void cia402_defaults(cia402_config *c)
{
    /* an EPOS4-class CST drive: a 1.5 N*m rated motor behind 100:1 */
    *c = (cia402_config){.node = 1,
                         .host_node = CIA402_NODE_MAX,
                         .rated_torque_nm = 1.5f,
                         .max_torque_pm = 1000,
                         .counts_per_rad = 4096.0f * 4.0f / (2.0f * 3.14159265f),
                         .velocity_units_per_rad_s = 60.0f / (2.0f * 3.14159265f),
                         .heartbeat_period_us = 100000,
                         .heartbeat_timeout_us = 300000};
}

void device_config_default(device_config *c)
{
    memset(c, 0, sizeof *c);
    snprintf(c->name, sizeof c->name, "default");
    c->drive = DEVICE_DRIVE_MIT;
    c->mit_model = MIT_AK80_9;
    c->mit_ranges = *mit_model_ranges(MIT_AK80_9);
    c->drive_id = 1;
    c->reply_id = MIT_DEFAULT_REPLY_ID;
    cia402_defaults(&c->cia402);
    c->tx = (motor_transmission){.ratio = 8.0f, .direction = 1.0f, .zero_rad = 0.0f};
    c->body_mass_kg = (float)DEVICE_REF_MASS_KG;
    fw_default_config(&c->fw, 1000.0f);
}

/* ---- the schema ------------------------------------------------------------------- */

typedef struct {
    sy_doc *d;
    device_config *c;
} reader;

/* An integer member: key, range, size and offset in device_config. */
typedef struct {
    const char *key;
    long lo, hi;
    size_t size, offset;
} int_field;

static int read_int_field(reader *r, const sy_node *map, const int_field *f)
{
    const int vi = sy_lookup(r->d, map, f->key);
    if (vi < 0)
        return 0; /* optional: the default stays */
    long v;
    if (sy_integer(r->d, sy_node_at(r->d, vi), f->key, f->lo, f->hi, &v))
        return -1;
    char *dst = (char *)r->c + f->offset;
    if (f->size == 1) {
        const uint8_t u = (uint8_t)v;
        memcpy(dst, &u, 1);
    } else if (f->size == 2) {
        const uint16_t u = (uint16_t)v;
        memcpy(dst, &u, 2);
    } else {
        const uint32_t u = (uint32_t)v;
        memcpy(dst, &u, 4);
    }
    return 0;
}

/* A mapping whose keys are `keys`; its optional float fields (offsets into
 * device_config, dflt unused: absent keys keep the defaults) and integer
 * fields. */
static int read_map(reader *r, const sy_node *map, const char *where, const char *const *keys,
                    int n_keys, const sy_num_field *nums, int n_nums, const int_field *ints,
                    int n_ints)
{
    if (sy_expect_kind(r->d, map, SY_MAP, where) || sy_check_keys(r->d, map, keys, n_keys, where))
        return -1;
    for (int i = 0; i < n_nums; i++)
        if ((nums[i].required || sy_lookup(r->d, map, nums[i].key) >= 0) &&
            sy_read_number_field(r->d, map, &nums[i], where, r->c))
            return -1;
    for (int i = 0; i < n_ints; i++)
        if (read_int_field(r, map, &ints[i]))
            return -1;
    return 0;
}

#define OFS(m) offsetof(device_config, m)
#define NUM(k, lo, hi, member)                                                                     \
    {                                                                                              \
        k, false, lo, hi, false, false, 1.0, 0, OFS(member)                                        \
    }
#define NUM_OPEN(k, lo, hi, member)                                                                \
    {                                                                                              \
        k, false, lo, hi, true, false, 1.0, 0, OFS(member)                                         \
    }
#define INT(k, lo, hi, member)                                                                     \
    {                                                                                              \
        k, lo, hi, sizeof(((device_config *)0)->member), OFS(member)                               \
    }

/* drive: driver, model, id, reply_id, ranges (MIT), cia402 (CiA 402) */
static const char *const drive_keys[] = {"driver", "model", "id", "reply_id", "ranges", "cia402"};
static const char *const driver_names[] = {"mit", "cia402"};
static const char *const range_keys[] = {"p_rad", "v_rad_s", "t_nm", "kp_max", "kd_max"};
static const sy_num_field range_fields[] = {
    NUM_OPEN("p_rad", 0, 1000, mit_ranges.p_max_rad),
    NUM_OPEN("v_rad_s", 0, 10000, mit_ranges.v_max_rad_s),
    NUM_OPEN("t_nm", 0, 1000, mit_ranges.t_max_nm),
    NUM_OPEN("kp_max", 0, 1e5, mit_ranges.kp_max),
    NUM_OPEN("kd_max", 0, 1e4, mit_ranges.kd_max),
};
static const char *const cia402_keys[] = {
    "rated_torque_nm",     "max_torque_permille",  "counts_per_rad", "velocity_units_per_rad_s",
    "heartbeat_period_ms", "heartbeat_timeout_ms", "host_node"};
static const sy_num_field cia402_nums[] = {
    NUM_OPEN("rated_torque_nm", 0, 1000, cia402.rated_torque_nm),
    NUM_OPEN("counts_per_rad", 0, 1e9, cia402.counts_per_rad),
    NUM_OPEN("velocity_units_per_rad_s", 0, 1e9, cia402.velocity_units_per_rad_s),
};
static const int_field cia402_ints[] = {
    INT("max_torque_permille", 1, 32767, cia402.max_torque_pm),
    INT("host_node", 1, CIA402_NODE_MAX, cia402.host_node),
};

/* The MIT ranges are symmetric; the file gives the magnitudes. */
static void mirror_ranges(mit_ranges *r)
{
    r->p_min_rad = -r->p_max_rad;
    r->v_min_rad_s = -r->v_max_rad_s;
    r->t_min_nm = -r->t_max_nm;
    r->kp_min = 0.0f;
    r->kd_min = 0.0f;
}

static int read_heartbeat_ms(reader *r, const sy_node *map, const char *key, uint32_t *us)
{
    const int vi = sy_lookup(r->d, map, key);
    long ms;
    if (vi < 0)
        return 0;
    if (sy_integer(r->d, sy_node_at(r->d, vi), key, 1, 60000, &ms))
        return -1;
    *us = (uint32_t)ms * 1000u;
    return 0;
}

static int read_cia402(reader *r, const sy_node *n)
{
    if (read_map(r, n, "drive.cia402", cia402_keys, N_OF(cia402_keys), cia402_nums,
                 N_OF(cia402_nums), cia402_ints, N_OF(cia402_ints)))
        return -1;
    return read_heartbeat_ms(r, n, "heartbeat_period_ms", &r->c->cia402.heartbeat_period_us) ||
           read_heartbeat_ms(r, n, "heartbeat_timeout_ms", &r->c->cia402.heartbeat_timeout_us);
}

static int read_model(reader *r, const sy_node *map)
{
    const int mi = sy_lookup(r->d, map, "model");
    if (mi < 0)
        return 0;
    const sy_node *n = sy_node_at(r->d, mi);
    if (r->c->drive != DEVICE_DRIVE_MIT)
        return SY_FAIL(r->d, n, "drive.model names an MIT drive (driver: mit)");
    if (n->kind != SY_SCALAR || !mit_model_from_name(n->text, &r->c->mit_model))
        return SY_FAIL(r->d, n,
                       "drive.model must be ak80-9, ak70-10, ak10-9, ak60-6, ak80-6 or "
                       "ak80-64, found %s",
                       n->kind == SY_SCALAR ? n->text : "no name");
    r->c->mit_ranges = *mit_model_ranges(r->c->mit_model);
    return 0;
}

static int read_drive_kind(reader *r, const sy_node *map)
{
    int di, kind;
    if (sy_require(r->d, map, "driver", "drive", &di) ||
        sy_enum(r->d, sy_node_at(r->d, di), "drive.driver", driver_names, 2, &kind))
        return -1;
    r->c->drive = (device_drive)kind;
    return 0;
}

/* Keys that belong to the other drive kind are errors, not ignored. */
static int refuse_other_kind(reader *r, const sy_node *map)
{
    const bool mit = r->c->drive == DEVICE_DRIVE_MIT;
    const char *const keys[] = {"reply_id", "ranges", "cia402"};
    const bool mit_only[] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        const int vi = sy_lookup(r->d, map, keys[i]);
        if (vi >= 0 && mit_only[i] != mit)
            return SY_FAIL(r->d, sy_node_at(r->d, vi), "drive.%s does not apply to driver: %s",
                           keys[i], mit ? "mit" : "cia402");
    }
    return 0;
}

static int read_drive(reader *r, const sy_node *map)
{
    if (sy_expect_kind(r->d, map, SY_MAP, "drive") ||
        sy_check_keys(r->d, map, drive_keys, N_OF(drive_keys), "drive") ||
        read_drive_kind(r, map) || refuse_other_kind(r, map) || read_model(r, map))
        return -1;
    const bool mit = r->c->drive == DEVICE_DRIVE_MIT;
    const int_field id = {"id", 1, mit ? (long)MIT_MOTOR_ID_MAX : (long)CIA402_NODE_MAX,
                          sizeof r->c->drive_id, OFS(drive_id)};
    const int_field reply = {"reply_id", 0, HAL_CAN_SFF_MASK, sizeof r->c->reply_id, OFS(reply_id)};
    int ii;
    if (sy_require(r->d, map, "id", "drive", &ii) || read_int_field(r, map, &id) ||
        read_int_field(r, map, &reply))
        return -1;
    const int ri = sy_lookup(r->d, map, "ranges");
    if (ri >= 0 && read_map(r, sy_node_at(r->d, ri), "drive.ranges", range_keys, N_OF(range_keys),
                            range_fields, N_OF(range_fields), NULL, 0))
        return -1;
    mirror_ranges(&r->c->mit_ranges);
    const int ci = sy_lookup(r->d, map, "cia402");
    if (ci >= 0 && read_cia402(r, sy_node_at(r->d, ci)))
        return -1;
    r->c->cia402.node = (uint8_t)r->c->drive_id;
    if (mit && r->c->drive_id == r->c->reply_id)
        return SY_FAIL(r->d, sy_node_at(r->d, ii), "drive.id and drive.reply_id must differ");
    return 0;
}

/* transmission: ratio, direction, zero_deg */
static const char *const tx_keys[] = {"ratio", "direction", "zero_deg"};
static const sy_num_field tx_fields[] = {
    NUM_OPEN("ratio", 0, 1000, tx.ratio),
    {"zero_deg", false, -36000, 36000, false, false, DEG, 0, OFS(tx.zero_rad)},
};

static int read_transmission(reader *r, const sy_node *map)
{
    if (read_map(r, map, "transmission", tx_keys, N_OF(tx_keys), tx_fields, N_OF(tx_fields), NULL,
                 0))
        return -1;
    const int di = sy_lookup(r->d, map, "direction");
    long dir;
    if (di < 0)
        return 0;
    if (sy_integer(r->d, sy_node_at(r->d, di), "direction", -1, 1, &dir))
        return -1;
    if (dir == 0)
        return SY_FAIL(r->d, sy_node_at(r->d, di), "direction must be 1 or -1");
    r->c->tx.direction = (float)dir;
    return 0;
}

/* loadcell: id, extended, byte_offset, width, byte_order, scale_n_per_count, offset_counts */
static const char *const lc_keys[] = {"id",         "extended",          "byte_offset",  "width",
                                      "byte_order", "scale_n_per_count", "offset_counts"};
static const sy_num_field lc_nums[] = {
    NUM("scale_n_per_count", -1e6, 1e6, fw.loadcell.scale_n_per_count),
};
static const int_field lc_ints[] = {
    INT("id", 0, HAL_CAN_EFF_MASK, fw.loadcell.can_id),
    INT("byte_offset", 0, 7, fw.loadcell.byte_offset),
    INT("width", 2, 4, fw.loadcell.width),
    INT("offset_counts", INT32_MIN, INT32_MAX, fw.loadcell.offset_counts),
};
static const char *const order_names[] = {"little", "big"};

static int read_loadcell(reader *r, const sy_node *map)
{
    loadcell_config *lc = &r->c->fw.loadcell;
    if (read_map(r, map, "loadcell", lc_keys, N_OF(lc_keys), lc_nums, N_OF(lc_nums), lc_ints,
                 N_OF(lc_ints)))
        return -1;
    const int ei = sy_lookup(r->d, map, "extended"), oi = sy_lookup(r->d, map, "byte_order");
    int order;
    if ((ei >= 0 && sy_bool(r->d, sy_node_at(r->d, ei), "extended", &lc->extended)) ||
        (oi >= 0 && sy_enum(r->d, sy_node_at(r->d, oi), "byte_order", order_names, 2, &order)))
        return -1;
    if (oi >= 0)
        lc->big_endian = order == 1;
    if (!loadcell_config_valid(lc))
        return SY_FAIL(r->d, map,
                       "loadcell: width 2 or 4 bytes ending within 8, a non-zero scale, and "
                       "an ID that fits %s frames",
                       lc->extended ? "extended" : "standard");
    return 0;
}

/* participant: body_mass_kg; the gait thresholds follow unless gait: sets them */
static const char *const part_keys[] = {"body_mass_kg"};
static const sy_num_field part_fields[] = {
    {"body_mass_kg", true, DEVICE_MASS_MIN_KG, DEVICE_MASS_MAX_KG, false, false, 1.0, 0,
     OFS(body_mass_kg)},
};

static void scale_thresholds(device_config *c)
{
    const double per_ref = (double)c->body_mass_kg / (double)(float)DEVICE_REF_MASS_KG;
    c->fw.ctl.gait.load_on_n = (float)(DEVICE_LOAD_ON_N * per_ref);
    c->fw.ctl.gait.load_off_n = (float)(DEVICE_LOAD_OFF_N * per_ref);
}

static const char *const gait_keys[] = {"load_on_n",    "load_off_n",   "debounce_s",
                                        "min_stride_s", "period_min_s", "period_max_s",
                                        "outlier_frac", "stop_factor",  "walk_strides"};
static const sy_num_field gait_nums[] = {
    NUM_OPEN("load_on_n", 0, 5000, fw.ctl.gait.load_on_n),
    NUM("load_off_n", 0, 5000, fw.ctl.gait.load_off_n),
    NUM("debounce_s", 0, 0.2, fw.ctl.gait.debounce_s),
    NUM_OPEN("min_stride_s", 0, 5, fw.ctl.gait.min_stride_s),
    NUM_OPEN("period_min_s", 0, 5, fw.ctl.gait.period_min_s),
    NUM_OPEN("period_max_s", 0, 10, fw.ctl.gait.period_max_s),
    NUM_OPEN("outlier_frac", 0, 1, fw.ctl.gait.outlier_frac),
    NUM("stop_factor", 1, 10, fw.ctl.gait.stop_factor),
};
static const int_field gait_ints[] = {
    INT("walk_strides", 1, GAIT_HISTORY, fw.ctl.gait.walk_strides),
};

/* limits: the supervisor's and the torque law's */
static const char *const limit_keys[] = {
    "hw_torque_max_nm",   "velocity_max_rad_s", "temp_max_c",     "kd_safe_nm_s_per_rad",
    "safe_torque_max_nm", "soft_start_s",       "toe_off_ramp_s", "ff_load_lever_m"};
static const sy_num_field limit_nums[] = {
    NUM_OPEN("hw_torque_max_nm", 0, 1000, fw.ctl.safety.hw_torque_max_nm),
    NUM_OPEN("velocity_max_rad_s", 0, 1000, fw.ctl.safety.velocity_max_rad_s),
    NUM("temp_max_c", 0, 200, fw.ctl.safety.temp_max_c),
    NUM_OPEN("kd_safe_nm_s_per_rad", 0, 100, fw.ctl.safety.kd_safe_nm_s_per_rad),
    NUM_OPEN("safe_torque_max_nm", 0, 1000, fw.ctl.safety.safe_torque_max_nm),
    NUM("soft_start_s", 0, 10, fw.ctl.safety.soft_start_s),
    NUM("toe_off_ramp_s", 0, 1, fw.ctl.toe_off_ramp_s),
    NUM("ff_load_lever_m", 0, 1, fw.ctl.ff_load_lever_m),
};

/* timing: the loop rate and the tolerances in cycles (or seconds) */
static const char *const timing_keys[] = {
    "rate_hz",           "max_driver_age_cycles", "max_load_age_cycles", "max_dt_periods",
    "glitch_cycles",     "glitch_window_cycles",  "load_stuck_s",        "driver_stuck_torque_nm",
    "max_tx_full",       "driver_stuck_replies",  "calibrate_replies",   "calibrate_timeout_s",
    "zero_on_calibrate", "bus_errors_per_s"};
static const sy_num_field timing_nums[] = {
    NUM("rate_hz", FW_RATE_MIN_HZ, FW_RATE_MAX_HZ, fw.rate_hz),
    NUM("driver_stuck_torque_nm", 0, 1000, fw.ctl.safety.driver_stuck_torque_nm),
    NUM_OPEN("calibrate_timeout_s", 0, 60, fw.calibrate_timeout_s),
};
static const int_field timing_ints[] = {
    INT("max_driver_age_cycles", 0, 1000, fw.ctl.safety.max_driver_age_cycles),
    INT("max_load_age_cycles", 0, 1000, fw.ctl.safety.max_load_age_cycles),
    INT("glitch_cycles", 0, 2, fw.ctl.safety.glitch_cycles),
    INT("glitch_window_cycles", 1, SAFE_GLITCH_WINDOW_MAX, fw.ctl.safety.glitch_window_cycles),
    INT("max_tx_full", 1, 1000, fw.max_tx_full),
    INT("driver_stuck_replies", 0, 10000, fw.ctl.safety.driver_stuck_replies),
    INT("calibrate_replies", 1, 10000, fw.calibrate_replies),
    INT("bus_errors_per_s", 0, FW_BUS_ERRORS_MAX_PER_S, fw.bus_errors_per_s),
};

/* Timing given per cycle or per second becomes what the firmware counts. */
static int read_timing(reader *r, const sy_node *map)
{
    fw_config *f = &r->c->fw;
    const float old_rate = f->rate_hz;
    const float dt_periods = f->ctl.safety.max_dt_s * old_rate;
    const float stuck_s = (float)f->ctl.safety.load_stuck_cycles / old_rate;
    if (read_map(r, map, "timing", timing_keys, N_OF(timing_keys), timing_nums, N_OF(timing_nums),
                 timing_ints, N_OF(timing_ints)))
        return -1;
    double periods = dt_periods, stuck = stuck_s;
    const int pi = sy_lookup(r->d, map, "max_dt_periods"),
              si = sy_lookup(r->d, map, "load_stuck_s");
    const int zi = sy_lookup(r->d, map, "zero_on_calibrate");
    if ((pi >= 0 && sy_number(r->d, sy_node_at(r->d, pi), "max_dt_periods", &periods)) ||
        (si >= 0 && sy_number(r->d, sy_node_at(r->d, si), "load_stuck_s", &stuck)) ||
        (zi >= 0 &&
         sy_bool(r->d, sy_node_at(r->d, zi), "zero_on_calibrate", &f->zero_on_calibrate)))
        return -1;
    if (!(periods >= 1 && periods <= 100))
        return SY_FAIL(r->d, sy_node_at(r->d, pi), "max_dt_periods must be in [1, 100]");
    if (!(stuck >= 0 && stuck <= 60))
        return SY_FAIL(r->d, sy_node_at(r->d, si), "load_stuck_s must be in [0, 60]");
    f->ctl.safety.max_dt_s = (float)periods / f->rate_hz;
    f->ctl.safety.load_stuck_cycles = (uint16_t)(stuck * f->rate_hz);
    f->ctl.dt_nominal_s = 1.0f / f->rate_hz;
    return 0;
}

static const char *const top_keys[] = {"format",      "name", "drive",  "transmission", "loadcell",
                                       "participant", "gait", "limits", "timing"};

static int read_sections(reader *r, const sy_node *root)
{
    int di, ti, li, pi;
    if (sy_require(r->d, root, "drive", "the configuration", &di) ||
        sy_require(r->d, root, "transmission", "the configuration", &ti) ||
        sy_require(r->d, root, "loadcell", "the configuration", &li) ||
        sy_require(r->d, root, "participant", "the configuration", &pi))
        return -1;
    if (read_drive(r, sy_node_at(r->d, di)) || read_transmission(r, sy_node_at(r->d, ti)) ||
        read_loadcell(r, sy_node_at(r->d, li)) ||
        read_map(r, sy_node_at(r->d, pi), "participant", part_keys, N_OF(part_keys), part_fields,
                 N_OF(part_fields), NULL, 0))
        return -1;
    scale_thresholds(r->c);
    const int gi = sy_lookup(r->d, root, "gait"), mi = sy_lookup(r->d, root, "limits");
    const int xi = sy_lookup(r->d, root, "timing");
    if ((gi >= 0 && read_map(r, sy_node_at(r->d, gi), "gait", gait_keys, N_OF(gait_keys), gait_nums,
                             N_OF(gait_nums), gait_ints, N_OF(gait_ints))) ||
        (mi >= 0 && read_map(r, sy_node_at(r->d, mi), "limits", limit_keys, N_OF(limit_keys),
                             limit_nums, N_OF(limit_nums), NULL, 0)) ||
        (xi >= 0 && read_timing(r, sy_node_at(r->d, xi))))
        return -1;
    if (!gait_params_valid(&r->c->fw.ctl.gait))
        return SY_FAIL(r->d, gi >= 0 ? sy_node_at(r->d, gi) : sy_node_at(r->d, pi),
                       "gait thresholds inconsistent (load_on_n > load_off_n, period_min_s < "
                       "period_max_s)");
    if (!safe_params_valid(&r->c->fw.ctl.safety))
        return SY_FAIL(r->d, root,
                       "supervisor parameters inconsistent (glitch_cycles < "
                       "glitch_window_cycles, every limit > 0)");
    return 0;
}

static int read_config(sy_doc *d, device_config *c)
{
    const sy_node *root = sy_root(d);
    if (sy_expect_kind(d, root, SY_MAP, "a device configuration") ||
        sy_check_keys(d, root, top_keys, N_OF(top_keys), "the configuration"))
        return -1;
    int fi, ni;
    double format;
    if (sy_require(d, root, "format", "the configuration", &fi) ||
        sy_number(d, sy_node_at(d, fi), "format", &format))
        return -1;
    if (format != DEVICE_CONFIG_FORMAT)
        return SY_FAIL(d, sy_node_at(d, fi), "format %s is not supported (this loader reads %d)",
                       sy_node_at(d, fi)->text, DEVICE_CONFIG_FORMAT);
    if (sy_require(d, root, "name", "the configuration", &ni) ||
        sy_string(d, sy_node_at(d, ni), "name", DEVICE_NAME_LEN - 1, true, c->name))
        return -1;
    reader r = {d, c};
    return read_sections(&r, root);
}

static int load_buffer(const char *name, const char *buf, size_t len, bool accept_unsigned,
                       device_config *out, sy_error *err, sy_crc *crc)
{
    sy_set_file(err, name);
    if (len > DEVICE_CONFIG_MAX_BYTES) {
        snprintf(err->msg, sizeof err->msg, "too large (%zu bytes, at most %d)", len,
                 DEVICE_CONFIG_MAX_BYTES);
        return -1;
    }
    const sy_crc c = sy_check_trailer(buf, len, HINT, err);
    if (crc)
        *crc = c;
    if (c != SY_CRC_VALID && !accept_unsigned)
        return -1;
    sy_set_file(err, name);
    sy_doc *d = sy_doc_new(err, DEVICE_CONFIG_MAX_BYTES);
    device_config *tmp = malloc(sizeof *tmp);
    int rc = d && tmp ? 0 : -1;
    if (rc == 0) {
        device_config_default(tmp);
        rc = sy_parse_tree(d, buf, len, "a device configuration mapping");
    }
    if (rc == 0)
        rc = read_config(d, tmp);
    if (rc == 0)
        *out = *tmp;
    free(tmp);
    sy_doc_free(d);
    return rc;
}

int device_config_load_buffer(const char *name, const char *buf, size_t len, device_config *out,
                              sy_error *err)
{
    return load_buffer(name, buf, len, false, out, err, NULL);
}

static int load_file(const char *path, bool accept_unsigned, device_config *out, sy_error *err,
                     sy_crc *crc)
{
    sy_set_file(err, path);
    char *buf;
    size_t len;
    if (file_read_regular(path, DEVICE_CONFIG_MAX_BYTES, &buf, &len, err->msg, sizeof err->msg))
        return -1;
    const int rc = load_buffer(path, buf, len, accept_unsigned, out, err, crc);
    free(buf);
    return rc;
}

int device_config_load_file(const char *path, device_config *out, sy_error *err)
{
    return load_file(path, false, out, err, NULL);
}

int device_config_load_unsigned(const char *path, device_config *out, sy_error *err, sy_crc *crc)
{
    return load_file(path, true, out, err, crc);
}

/* ---- the writer ------------------------------------------------------------------- */

static const char *num(char buf[40], float v, double scale)
{
    sy_float_text(buf, 40, v, scale);
    return buf;
}

static void write_drive(FILE *f, const device_config *c)
{
    char a[40], b[40], d[40], e[40], g[40];
    fprintf(f, "drive:\n  driver: %s\n", driver_names[c->drive]);
    if (c->drive == DEVICE_DRIVE_MIT) {
        const mit_ranges *r = &c->mit_ranges;
        fprintf(f, "  model: %s\n  id: %u\n  reply_id: 0x%03X\n", mit_model_name(c->mit_model),
                (unsigned)c->drive_id, (unsigned)c->reply_id);
        fprintf(f, "  ranges: {p_rad: %s, v_rad_s: %s, t_nm: %s, kp_max: %s, kd_max: %s}\n",
                num(a, r->p_max_rad, 1), num(b, r->v_max_rad_s, 1), num(d, r->t_max_nm, 1),
                num(e, r->kp_max, 1), num(g, r->kd_max, 1));
        return;
    }
    const cia402_config *k = &c->cia402;
    fprintf(f, "  id: %u\n  cia402:\n", (unsigned)c->drive_id);
    fprintf(f, "    rated_torque_nm: %s\n    max_torque_permille: %d\n",
            num(a, k->rated_torque_nm, 1), k->max_torque_pm);
    fprintf(f, "    counts_per_rad: %s\n    velocity_units_per_rad_s: %s\n",
            num(b, k->counts_per_rad, 1), num(d, k->velocity_units_per_rad_s, 1));
    fprintf(f, "    heartbeat_period_ms: %u\n    heartbeat_timeout_ms: %u\n    host_node: %u\n",
            (unsigned)(k->heartbeat_period_us / 1000u), (unsigned)(k->heartbeat_timeout_us / 1000u),
            (unsigned)k->host_node);
}

static void write_loadcell(FILE *f, const loadcell_config *lc)
{
    char a[40];
    fprintf(f, "loadcell:\n  id: 0x%03X\n  extended: %s\n  byte_offset: %u\n  width: %u\n",
            (unsigned)lc->can_id, lc->extended ? "true" : "false", (unsigned)lc->byte_offset,
            (unsigned)lc->width);
    fprintf(f, "  byte_order: %s\n  scale_n_per_count: %s\n  offset_counts: %d\n",
            order_names[lc->big_endian], num(a, lc->scale_n_per_count, 1), (int)lc->offset_counts);
}

/* Every float field of a table, from the configuration. */
static void write_nums(FILE *f, const device_config *c, const sy_num_field *fields, int n)
{
    char a[40];
    for (int i = 0; i < n; i++) {
        float v;
        memcpy(&v, (const char *)c + fields[i].offset, sizeof v);
        fprintf(f, "  %s: %s\n", fields[i].key, num(a, v, fields[i].scale));
    }
}

static long int_value(const device_config *c, const int_field *fld)
{
    const char *src = (const char *)c + fld->offset;
    if (fld->size == 1)
        return *(const uint8_t *)src;
    if (fld->size == 2)
        return *(const uint16_t *)src;
    int32_t v;
    memcpy(&v, src, sizeof v);
    return fld->lo < 0 ? (long)v : (long)(uint32_t)v;
}

static void write_ints(FILE *f, const device_config *c, const int_field *fields, int n)
{
    for (int i = 0; i < n; i++)
        fprintf(f, "  %s: %ld\n", fields[i].key, int_value(c, &fields[i]));
}

static void write_timing(FILE *f, const device_config *c)
{
    const fw_config *w = &c->fw;
    char a[40], b[40];
    fputs("timing:\n", f);
    write_nums(f, c, timing_nums, N_OF(timing_nums));
    write_ints(f, c, timing_ints, N_OF(timing_ints));
    fprintf(f, "  max_dt_periods: %s\n  load_stuck_s: %s\n  zero_on_calibrate: %s\n",
            num(a, w->ctl.safety.max_dt_s * w->rate_hz, 1),
            num(b, (float)w->ctl.safety.load_stuck_cycles / w->rate_hz, 1),
            w->zero_on_calibrate ? "true" : "false");
}

static int write_body(FILE *f, const void *arg)
{
    const device_config *c = arg;
    char a[40], b[40];
    fprintf(f, "format: %d\nname: ", DEVICE_CONFIG_FORMAT);
    sy_write_quoted(f, c->name);
    fputc('\n', f);
    write_drive(f, c);
    fprintf(f, "transmission:\n  ratio: %s\n  direction: %d\n  zero_deg: %s\n",
            num(a, c->tx.ratio, 1), c->tx.direction < 0 ? -1 : 1, num(b, c->tx.zero_rad, DEG));
    write_loadcell(f, &c->fw.loadcell);
    fprintf(f, "participant:\n  body_mass_kg: %s\ngait:\n", num(a, c->body_mass_kg, 1));
    write_nums(f, c, gait_nums, N_OF(gait_nums));
    write_ints(f, c, gait_ints, N_OF(gait_ints));
    fputs("limits:\n", f);
    write_nums(f, c, limit_nums, N_OF(limit_nums));
    write_timing(f, c);
    return ferror(f) ? -1 : 0;
}

int device_config_write(FILE *f, const char *header, const device_config *c)
{
    return sy_write_signed(f, header, write_body, c);
}
