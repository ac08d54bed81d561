/* SPDX-License-Identifier: Apache-2.0 */
/* The profile schema over a strict YAML document (firmware/host/strict_yaml.h):
 * the walk fills a temporary prof_profile, which is copied out only when
 * everything has passed. */
#include "firmware/host/profile_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "firmware/host/file_read.h"
#include "firmware/profile_bin.h"
#include "firmware/host/strict_yaml.h"

#define PEAK_ABS_MAX 1000.0

/* ---- the schema ------------------------------------------------------------ */

#define PCT 0.01
#define DEG (M_PI / 180.0)

static const sy_num_field pattern_fields[] = {
    {"start_pct", true, 0, 100, false, true, PCT, 0, offsetof(rf_pattern, start)},
    {"rise_pct", true, 0, 100, false, false, PCT, 0, offsetof(rf_pattern, rise)},
    {"fall_pct", true, 0, 100, false, false, PCT, 0, offsetof(rf_pattern, fall)},
    {"peak", true, -PEAK_ABS_MAX, PEAK_ABS_MAX, false, false, 1.0, 0, offsetof(rf_pattern, peak)},
};

#define GAIN_FIELDS                                                                                  \
    {"kp_nm_per_rad", true, 0, 5000, false, false, 1.0, 0, offsetof(pd_segment, kp_nm_per_rad)},     \
        {"kd_nm_s_per_rad",                                                                          \
         true,                                                                                       \
         0,                                                                                          \
         100,                                                                                        \
         false,                                                                                      \
         false,                                                                                      \
         1.0,                                                                                        \
         0,                                                                                          \
         offsetof(pd_segment, kd_nm_s_per_rad)},                                                     \
        {"theta_ref_deg", true, -90, 90, false, false, DEG, 0, offsetof(pd_segment, theta_ref_rad)}, \
    {                                                                                                \
        "omega_ref_deg_s", false, -1000, 1000, false, false, DEG, 0,                                 \
            offsetof(pd_segment, omega_ref_rad_s)                                                    \
    }

static const sy_num_field walk_fields[] = {
    {"phase_start_pct", true, 0, 100, false, true, PCT, 0, offsetof(pd_segment, phase_start)},
    GAIN_FIELDS,
};
static const sy_num_field stand_fields[] = {GAIN_FIELDS};

static const sy_num_field limit_fields[] = {
    {"peak_torque_nm", true, 0, 0 /* set to the hardware limit */, true, false, 1.0, 0,
     offsetof(safe_limits, torque_max_nm)},
    {"torque_rate_nm_per_s", true, 0, 1e5, true, false, 1.0, 0,
     offsetof(safe_limits, torque_rate_nm_per_s)},
    {"angle_min_deg", true, -90, 90, false, false, DEG, 0, offsetof(safe_limits, angle_min_rad)},
    {"angle_max_deg", true, -90, 90, false, false, DEG, 0, offsetof(safe_limits, angle_max_rad)},
};

#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int read_limits(sy_doc *L, const sy_node *n, prof_profile *p, float hw_max_nm)
{
    sy_num_field f[N_OF(limit_fields)];
    memcpy(f, limit_fields, sizeof f);
    f[0].max = hw_max_nm;
    if (sy_read_fields(L, n, f, N_OF(f), "limits", &p->limits))
        return -1;
    if (!(p->limits.angle_max_rad > p->limits.angle_min_rad))
        return SY_FAIL(L, sy_node_at(L, sy_lookup(L, n, "angle_max_deg")),
                       "angle_max_deg must be greater than angle_min_deg");
    return 0;
}

static int read_patterns(sy_doc *L, const sy_node *seq, prof_profile *p)
{
    if (sy_expect_kind(L, seq, SY_SEQ, "patterns"))
        return -1;
    int i = 0;
    for (int c = seq->first; c >= 0; c = sy_node_at(L, c)->next, i++) {
        const sy_node *item = sy_node_at(L, c);
        if (i >= RF_NUM_PATTERNS)
            return SY_FAIL(L, item, "more than %d patterns", RF_NUM_PATTERNS);
        rf_pattern *pat = &p->patterns[i];
        if (sy_read_fields(L, item, pattern_fields, N_OF(pattern_fields), "a pattern", pat))
            return -1;
        if ((double)pat->rise + (double)pat->fall > 1.0 + 1e-9)
            return SY_FAIL(L, item,
                           "pattern %d: rise_pct + fall_pct exceeds 100 (longer than a stride)",
                           i + 1);
        const double peak_nm = fabs((double)pat->peak) * (double)prof_torque_scale(p);
        if (peak_nm > (double)p->limits.torque_max_nm)
            return SY_FAIL(L, sy_node_at(L, sy_lookup(L, item, "peak")),
                           "pattern %d: peak %.4g N*m is above limits.peak_torque_nm (%.4g)", i + 1,
                           peak_nm, (double)p->limits.torque_max_nm);
        if (p->mode == PROF_MODE_PASSIVE && pat->peak != 0.0f)
            return SY_FAIL(L, sy_node_at(L, sy_lookup(L, item, "peak")),
                           "pattern %d: a passive profile adds no pattern torque (peak must be 0)",
                           i + 1);
    }
    if (i != RF_NUM_PATTERNS)
        return SY_FAIL(L, seq,
                       "exactly %d patterns are required, found %d (unused ones have peak: 0)",
                       RF_NUM_PATTERNS, i);
    return 0;
}

static int read_walk(sy_doc *L, const sy_node *seq, prof_profile *p)
{
    if (sy_expect_kind(L, seq, SY_SEQ, "walk_pd"))
        return -1;
    if (seq->count < 1)
        return SY_FAIL(L, seq, "walk_pd needs at least one segment");
    int i = 0;
    for (int c = seq->first; c >= 0; c = sy_node_at(L, c)->next, i++) {
        const sy_node *item = sy_node_at(L, c);
        if (i >= PD_MAX_SEGMENTS)
            return SY_FAIL(L, item, "more than %d walk_pd segments", PD_MAX_SEGMENTS);
        pd_segment *s = &p->walk.seg[i];
        if (sy_read_fields(L, item, walk_fields, N_OF(walk_fields), "a walk_pd segment", s))
            return -1;
        if (i > 0 && !(s->phase_start > p->walk.seg[i - 1].phase_start))
            return SY_FAIL(L, sy_node_at(L, sy_lookup(L, item, "phase_start_pct")),
                           "walk_pd segment %d: phase_start_pct must be greater than the previous "
                           "segment's",
                           i + 1);
        if (p->mode == PROF_MODE_PASSIVE && i > 0 &&
            (s->kp_nm_per_rad != p->walk.seg[0].kp_nm_per_rad ||
             s->theta_ref_rad != p->walk.seg[0].theta_ref_rad))
            return SY_FAIL(L, item,
                           "walk_pd segment %d: a passive profile keeps one spring (the same "
                           "kp_nm_per_rad and theta_ref_deg in every segment); only kd may change",
                           i + 1);
        if (p->mode == PROF_MODE_PASSIVE && s->omega_ref_rad_s != 0.0f)
            return SY_FAIL(L, sy_node_at(L, sy_lookup(L, item, "omega_ref_deg_s")),
                           "a passive profile must have omega_ref_deg_s 0");
    }
    p->walk.n = (uint8_t)i;
    return 0;
}

/* The node prof_validate's verdict is about: at[e] is the key's value node
 * (or -1), and in a sequence the pattern or segment `where`. */
static const sy_node *rejected_node(const sy_doc *L, prof_error e, int where,
                                    const int at[PROF_E_PASSIVE + 1])
{
    const sy_node *n = sy_node_at(L, (unsigned)e <= PROF_E_PASSIVE ? at[e] : -1);
    if (n && n->kind == SY_SEQ && where >= 0)
        n = sy_node_at(L, sy_seq_item(L, n, where));
    return n;
}

static const char *const top_keys[] = {"format",       "name",         "description", "mode",
                                       "torque_units", "body_mass_kg", "patterns",    "walk_pd",
                                       "stand_pd",     "limits"};
static const char *const mode_names[] = {"powered", "passive"};
static const char *const unit_names[] = {"N*m", "N*m/kg"};

static int read_profile(sy_doc *L, prof_profile *p, float hw_max_nm)
{
    const sy_node *root = sy_root(L);
    if (sy_expect_kind(L, root, SY_MAP, "a profile"))
        return -1;
    if (sy_check_keys(L, root, top_keys, N_OF(top_keys), "the profile"))
        return -1;
    int fi, ni, mi, ui, pi, wi, si, li;
    if (sy_require(L, root, "format", "the profile", &fi) ||
        sy_require(L, root, "name", "the profile", &ni) ||
        sy_require(L, root, "mode", "the profile", &mi) ||
        sy_require(L, root, "torque_units", "the profile", &ui) ||
        sy_require(L, root, "limits", "the profile", &li) ||
        sy_require(L, root, "patterns", "the profile", &pi) ||
        sy_require(L, root, "walk_pd", "the profile", &wi) ||
        sy_require(L, root, "stand_pd", "the profile", &si))
        return -1;

    double format;
    if (sy_number(L, sy_node_at(L, fi), "format", &format))
        return -1;
    if (format != PROF_FORMAT_VERSION)
        return SY_FAIL(L, sy_node_at(L, fi),
                       "format %s is not supported (this loader reads format %d)",
                       sy_node_at(L, fi)->text, PROF_FORMAT_VERSION);
    if (sy_string(L, sy_node_at(L, ni), "name", PROF_NAME_LEN - 1, true, p->name))
        return -1;
    if (p->name[0] == '\0')
        return SY_FAIL(L, sy_node_at(L, ni), "name must not be empty");
    const int di = sy_lookup(L, root, "description");
    if (di >= 0 &&
        sy_string(L, sy_node_at(L, di), "description", PROF_DESC_LEN - 1, false, p->description))
        return -1;
    int mode, units;
    if (sy_enum(L, sy_node_at(L, mi), "mode", mode_names, 2, &mode) ||
        sy_enum(L, sy_node_at(L, ui), "torque_units", unit_names, 2, &units))
        return -1;
    p->mode = (prof_mode)mode;
    p->units = (prof_units)units;

    const int bi = sy_lookup(L, root, "body_mass_kg");
    if (p->units == PROF_UNITS_NM_PER_KG) {
        if (bi < 0)
            return SY_FAIL(L, sy_node_at(L, ui), "torque_units N*m/kg needs body_mass_kg");
        const sy_num_field mass = {"body_mass_kg",
                                   true,
                                   0,
                                   PROF_MASS_MAX_KG,
                                   true,
                                   false,
                                   1.0,
                                   0,
                                   offsetof(prof_profile, body_mass_kg)};
        if (sy_read_number_field(L, root, &mass, "the profile", p))
            return -1;
    } else if (bi >= 0) {
        return SY_FAIL(L, sy_node_at(L, bi),
                       "body_mass_kg is only allowed with torque_units: N*m/kg");
    }

    if (read_limits(L, sy_node_at(L, li), p, hw_max_nm) || read_patterns(L, sy_node_at(L, pi), p) ||
        read_walk(L, sy_node_at(L, wi), p) ||
        sy_read_fields(L, sy_node_at(L, si), stand_fields, N_OF(stand_fields), "stand_pd",
                       &p->stand))
        return -1;
    p->stand.phase_start = 0.0f;
    if (p->mode == PROF_MODE_PASSIVE && (p->stand.kp_nm_per_rad != p->walk.seg[0].kp_nm_per_rad ||
                                         p->stand.theta_ref_rad != p->walk.seg[0].theta_ref_rad ||
                                         p->stand.omega_ref_rad_s != 0.0f))
        return SY_FAIL(L, sy_node_at(L, si),
                       "a passive profile keeps one spring: stand_pd needs the same "
                       "kp_nm_per_rad and theta_ref_deg as walk_pd, and no omega_ref");

    int where;
    const prof_error e = prof_validate(p, hw_max_nm, &where);
    if (e == PROF_OK)
        return 0;
    const int at[PROF_E_PASSIVE + 1] = {
        [PROF_E_NAME] = ni,    [PROF_E_MODE] = mi,
        [PROF_E_UNITS] = ui,   [PROF_E_MASS] = bi >= 0 ? bi : ui,
        [PROF_E_PATTERN] = pi, [PROF_E_PATTERN_PEAK] = pi,
        [PROF_E_WALK] = wi,    [PROF_E_STAND] = si,
        [PROF_E_LIMITS] = li,  [PROF_E_PASSIVE] = where >= 0 ? pi : mi,
    };
    const sy_node *n = rejected_node(L, e, where, at);
    return SY_FAIL(L, n ? n : root, "profile rejected: %s", prof_error_text(e));
}

/* ---- public ---------------------------------------------------------------- */

/* ---- checksum trailer ------------------------------------------------------ */

#define TRAILER_HINT "if you edited the file by hand, check it and run `ankle-profile sign FILE`"

prof_yaml_crc prof_yaml_check_trailer(const char *buf, size_t len, prof_yaml_error *err)
{
    return sy_check_trailer(buf, len, TRAILER_HINT, err);
}

int prof_yaml_load_buffer_ex(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                             unsigned flags, prof_profile *out, prof_yaml_error *err,
                             prof_yaml_crc *crc)
{
    sy_set_file(err, name);
    if (len > PROF_YAML_MAX_BYTES) {
        snprintf(err->msg, sizeof err->msg, "file too large (%zu bytes, at most %d)", len,
                 PROF_YAML_MAX_BYTES);
        return -1;
    }
    if (!(hw_torque_max_nm > 0.0f) || !isfinite(hw_torque_max_nm)) {
        snprintf(err->msg, sizeof err->msg, "hardware torque limit must be > 0");
        return -1;
    }
    if (len == 0) {
        if (crc)
            *crc = PROF_YAML_CRC_MISSING;
        err->line = err->col = 1;
        snprintf(err->msg, sizeof err->msg, "empty file: expected a profile mapping");
        return -1;
    }
    /* The trailer first: a file cut short is reported as that, whatever
     * its prefix happens to parse as. */
    const prof_yaml_crc c = prof_yaml_check_trailer(buf, len, err);
    if (crc)
        *crc = c;
    if (c != PROF_YAML_CRC_VALID && !(flags & PROF_YAML_ACCEPT_UNSIGNED))
        return -1;
    sy_set_file(err, name);
    sy_doc *L = sy_doc_new(err, PROF_YAML_MAX_BYTES);
    if (!L)
        return -1;
    prof_profile *tmp = calloc(1, sizeof *tmp);
    int rc = tmp ? 0 : sy_fail(L, 0, 0, "out of memory");
    if (rc == 0)
        rc = sy_parse_tree(L, buf, len, "a profile mapping");
    if (rc == 0)
        rc = read_profile(L, tmp, hw_torque_max_nm);
    if (rc == 0)
        *out = *tmp;
    free(tmp);
    sy_doc_free(L);
    return rc;
}

int prof_yaml_load_buffer(const char *name, const char *buf, size_t len, float hw_torque_max_nm,
                          prof_profile *out, prof_yaml_error *err)
{
    return prof_yaml_load_buffer_ex(name, buf, len, hw_torque_max_nm, 0, out, err, NULL);
}

int prof_yaml_load_file_ex(const char *path, float hw_torque_max_nm, unsigned flags,
                           prof_profile *out, prof_yaml_error *err, prof_yaml_crc *crc)
{
    sy_set_file(err, path);
    char *buf;
    size_t len;
    if (file_read_regular(path, PROF_YAML_MAX_BYTES, &buf, &len, err->msg, sizeof err->msg))
        return -1;
    const int rc = prof_yaml_load_buffer_ex(path, buf, len, hw_torque_max_nm, flags, out, err, crc);
    free(buf);
    return rc;
}

int prof_yaml_load_file(const char *path, float hw_torque_max_nm, prof_profile *out,
                        prof_yaml_error *err)
{
    return prof_yaml_load_file_ex(path, hw_torque_max_nm, 0, out, err, NULL);
}

void prof_yaml_format_error(const prof_yaml_error *err, char *buf, size_t n)
{
    sy_format_error(err, buf, n);
}

/* ---- writer ---------------------------------------------------------------- */

static void write_gains(FILE *f, const pd_segment *s)
{
    char kp[32], kd[32], th[32], om[32];
    sy_float_text(kp, sizeof kp, s->kp_nm_per_rad, 1.0);
    sy_float_text(kd, sizeof kd, s->kd_nm_s_per_rad, 1.0);
    sy_float_text(th, sizeof th, s->theta_ref_rad, DEG);
    sy_float_text(om, sizeof om, s->omega_ref_rad_s, DEG);
    fprintf(f, "kp_nm_per_rad: %s, kd_nm_s_per_rad: %s, theta_ref_deg: %s", kp, kd, th);
    if (s->omega_ref_rad_s != 0.0f)
        fprintf(f, ", omega_ref_deg_s: %s", om);
}

/* The canonical text, without header or trailer. */
static int write_body(FILE *f, const prof_profile *p)
{
    char a[32], b[32], c[32], d[32];
    fprintf(f, "format: %d\nname: ", PROF_FORMAT_VERSION);
    sy_write_quoted(f, p->name);
    if (p->description[0]) {
        fputs("\ndescription: ", f);
        sy_write_quoted(f, p->description);
    }
    fprintf(f, "\nmode: %s\ntorque_units: %s\n", mode_names[p->mode], unit_names[p->units]);
    if (p->units == PROF_UNITS_NM_PER_KG) {
        sy_float_text(a, sizeof a, p->body_mass_kg, 1.0);
        fprintf(f, "body_mass_kg: %s\n", a);
    }
    fputs("patterns: # start, rise, fall in % of the gait cycle; peak in torque_units\n", f);
    for (int i = 0; i < RF_NUM_PATTERNS; i++) {
        const rf_pattern *r = &p->patterns[i];
        sy_float_text(a, sizeof a, r->start, PCT);
        sy_float_text(b, sizeof b, r->rise, PCT);
        sy_float_text(c, sizeof c, r->fall, PCT);
        sy_float_text(d, sizeof d, r->peak, 1.0);
        fprintf(f, "  - {start_pct: %s, rise_pct: %s, fall_pct: %s, peak: %s}\n", a, b, c, d);
    }
    fputs("walk_pd:\n", f);
    for (int i = 0; i < p->walk.n; i++) {
        sy_float_text(a, sizeof a, p->walk.seg[i].phase_start, PCT);
        fprintf(f, "  - {phase_start_pct: %s, ", a);
        write_gains(f, &p->walk.seg[i]);
        fputs("}\n", f);
    }
    fputs("stand_pd: {", f);
    write_gains(f, &p->stand);
    fputs("}\nlimits:\n", f);
    sy_float_text(a, sizeof a, p->limits.torque_max_nm, 1.0);
    sy_float_text(b, sizeof b, p->limits.torque_rate_nm_per_s, 1.0);
    sy_float_text(c, sizeof c, p->limits.angle_min_rad, DEG);
    sy_float_text(d, sizeof d, p->limits.angle_max_rad, DEG);
    fprintf(f,
            "  peak_torque_nm: %s\n  torque_rate_nm_per_s: %s\n  angle_min_deg: %s\n"
            "  angle_max_deg: %s\n",
            a, b, c, d);
    return ferror(f) ? -1 : 0;
}

/* Comment lines only, each '#' first; a missing last newline is added. */
static int write_body_cb(FILE *f, const void *p)
{
    return write_body(f, p);
}

int prof_yaml_write(FILE *f, const char *header, const prof_profile *p)
{
    return sy_write_signed(f, header, write_body_cb, p);
}
