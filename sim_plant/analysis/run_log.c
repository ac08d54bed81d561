/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/analysis/run_log.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LINE_MAX_BYTES 4096
#define COMMENT_PREFIX "# ankle-ctl "
#define MASS_KEY       ", body mass "

static const char *const column_names[RUN_NCOLUMNS] = {
    [RUN_T_S] = "t_s",
    [RUN_CYCLE] = "cycle",
    [RUN_STATE] = "state",
    [RUN_PHASE_PCT] = "phase_pct",
    [RUN_WALKING] = "walking",
    [RUN_HEEL_STRIKE] = "heel_strike",
    [RUN_ANGLE_DEG] = "angle_deg",
    [RUN_VELOCITY_DEG_S] = "velocity_deg_s",
    [RUN_LOAD_N] = "load_n",
    [RUN_TORQUE_FF_NM] = "torque_ff_nm",
    [RUN_TORQUE_PD_NM] = "torque_pd_nm",
    [RUN_TORQUE_CMD_NM] = "torque_cmd_nm",
    [RUN_TORQUE_MEAS_NM] = "torque_meas_nm",
    [RUN_TEMP_C] = "temp_c",
    [RUN_FAULTS] = "faults",
    [RUN_PHASE_TRUE_PCT] = "phase_true_pct",
    [RUN_TORQUE_DELIVERED_NM] = "torque_delivered_nm",
    [RUN_VGRF_N] = "vgrf_n",
};
#define FIRST_SIL_COLUMN RUN_PHASE_TRUE_PCT

const char *run_column_name(run_column c)
{
    return c < RUN_NCOLUMNS ? column_names[c] : "?";
}

/* Read one line without its end of line; false at the end or on a line too long. */
static bool read_line(run_reader *r, char *buf, size_t n, bool *too_long)
{
    *too_long = false;
    if (!fgets(buf, (int)n, r->f))
        return false;
    r->line++;
    size_t len = strlen(buf);
    if (len > 0 && buf[len - 1] == '\n') {
        buf[--len] = '\0';
        if (len > 0 && buf[len - 1] == '\r') /* a log that went through Windows */
            buf[--len] = '\0';
    } else if (!feof(r->f)) {
        *too_long = true;
    } else {
        r->unterminated = true; /* the last line, without its end of line */
    }
    return true;
}

/* Split line at commas in place; the number of fields, or -1 beyond max. */
static int split(char *line, char **field, int max)
{
    int k = 0;
    for (char *p = line;; p++) {
        if (k == max)
            return -1;
        field[k++] = p;
        p = strchr(p, ',');
        if (!p)
            return k;
        *p = '\0';
    }
}

static void parse_comment(run_reader *r, const char *line)
{
    snprintf(r->version, sizeof r->version, "unknown");
    r->body_mass_kg = NAN;
    if (strncmp(line, COMMENT_PREFIX, strlen(COMMENT_PREFIX)) != 0) {
        snprintf(r->source, sizeof r->source, "%s", line + (line[0] == '#'));
        return;
    }
    const char *v = line + strlen(COMMENT_PREFIX), *comma = strchr(v, ',');
    const size_t vlen = comma ? (size_t)(comma - v) : strlen(v);
    snprintf(r->version, sizeof r->version, "%.*s", (int)vlen, v);
    snprintf(r->source, sizeof r->source, "%s", comma ? comma + 2 - (comma[1] != ' ') : "");
    const char *m = strstr(line, MASS_KEY);
    if (m) {
        char *end;
        const double kg = strtod(m + strlen(MASS_KEY), &end);
        if (end != m + strlen(MASS_KEY) && strncmp(end, " kg", 3) == 0 && kg > 0 && kg < 1000)
            r->body_mass_kg = kg;
    }
}

static int fail(run_reader *r, char *err, size_t n, const char *what, const char *detail)
{
    snprintf(err, n, "%s:%lu: %s%s", r->path, r->line, what, detail ? detail : "");
    return -1;
}

static int parse_header(run_reader *r, char *line, char *err, size_t n)
{
    char *field[RUN_FIELDS_MAX];
    const int k = split(line, field, RUN_FIELDS_MAX);
    if (k < 0)
        return fail(r, err, n, "more columns than a telemetry log has", NULL);
    for (int c = 0; c < RUN_NCOLUMNS; c++) {
        r->field_of[c] = -1;
        for (int i = 0; i < k; i++)
            if (strcmp(field[i], column_names[c]) == 0) {
                if (r->field_of[c] >= 0)
                    return fail(r, err, n, "a column twice: ", column_names[c]);
                r->field_of[c] = i;
            }
        if (c < FIRST_SIL_COLUMN && r->field_of[c] < 0)
            return fail(r, err, n, "no column ", column_names[c]);
    }
    r->nfields = k;
    r->sil = r->field_of[RUN_TORQUE_DELIVERED_NM] >= 0;
    return 0;
}

int run_open(run_reader *r, const char *path, char *err, size_t n)
{
    memset(r, 0, sizeof *r);
    snprintf(r->path, sizeof r->path, "%s", path);
    r->last_t_s = -INFINITY;
    if (!(r->f = fopen(path, "r"))) {
        snprintf(err, n, "cannot read %s: %s", path, strerror(errno));
        return -1;
    }
    char line[LINE_MAX_BYTES];
    bool too_long;
    int rc = 0;
    if (!read_line(r, line, sizeof line, &too_long) || too_long || line[0] != '#')
        rc = fail(r, err, n, "not a telemetry log: no '# ankle-ctl VERSION, SOURCE' line", NULL);
    else
        parse_comment(r, line);
    if (rc == 0 && (!read_line(r, line, sizeof line, &too_long) || too_long))
        rc = fail(r, err, n, "no header line", NULL);
    if (rc == 0)
        rc = parse_header(r, line, err, n);
    if (rc != 0)
        run_close(r);
    return rc;
}

static bool parse_state(const char *s, fw_mode *m)
{
    for (fw_mode i = FW_BOOT; i <= FW_FAULT; i++)
        if (strcmp(s, fw_mode_name(i)) == 0) {
            *m = i;
            return true;
        }
    return false;
}

/* A number field: strtod's syntax, all of it ("nan" is a sensor's NaN). */
static bool parse_number(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && errno != ERANGE;
}

static int parse_fields(run_reader *r, char **field, run_row *row, char *err, size_t n)
{
    for (int c = 0; c < RUN_NCOLUMNS; c++) {
        row->v[c] = NAN;
        const int i = r->field_of[c];
        if (i < 0)
            continue;
        if (c == RUN_STATE) {
            if (!parse_state(field[i], &row->state))
                return fail(r, err, n, "unknown state: ", field[i]);
        } else if (c == RUN_FAULTS) {
            snprintf(row->faults, sizeof row->faults, "%s", field[i]);
        } else if (!parse_number(field[i], &row->v[c])) {
            char what[80];
            snprintf(what, sizeof what, "%s is not a number: ", column_names[c]);
            return fail(r, err, n, what, field[i]);
        }
    }
    return 0;
}

int run_next(run_reader *r, run_row *row, char *err, size_t n)
{
    char line[LINE_MAX_BYTES], *field[RUN_FIELDS_MAX];
    bool too_long;
    if (!read_line(r, line, sizeof line, &too_long))
        return ferror(r->f) ? fail(r, err, n, "read error", NULL) : 0;
    if (too_long)
        return fail(r, err, n, "line too long (or a NUL byte in it)", NULL);
    if (r->unterminated) { /* every writer ends a row with its end of line */
        r->cut_line = r->line;
        return 0;
    }
    const int k = split(line, field, RUN_FIELDS_MAX);
    if (k != r->nfields) {
        char what[80];
        snprintf(what, sizeof what, "%d fields, the header has %d", k < 0 ? RUN_FIELDS_MAX : k,
                 r->nfields);
        return fail(r, err, n, what, k < r->nfields ? " (a row cut short?)" : NULL);
    }
    if (parse_fields(r, field, row, err, n) != 0)
        return -1;
    const double t = row->v[RUN_T_S];
    if (!isfinite(t) || t < r->last_t_s)
        return fail(r, err, n, "t_s does not advance", NULL);
    r->last_t_s = t;
    return 1;
}

void run_close(run_reader *r)
{
    if (r->f)
        fclose(r->f);
    r->f = NULL;
}
