/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-candecode: read a candump log (file or stdin) and print one JSON
 * object per frame with the decoded fields of the chosen driver.
 *   ankle-candecode --driver mit --model ak80-9 [--id 1] [--reply-id 0] [FILE]
 *   ankle-candecode --driver cia402 [--node 1] [FILE]
 * Fields carry units: p_des_rad, v_des_rad_s, kp, kd, t_ff_nm for MIT
 * commands; id, p_rad, v_rad_s, t_nm, temp_c, error for replies; "kind"
 * says which. A malformed line is reported on stderr as FILE:LINE and makes
 * the exit status 1; the other lines are still decoded.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/candump.h"
#include "hal/motor_cia402.h"
#include "hal/motor_mit.h"

typedef struct {
    bool cia402;
    mit_ranges ranges;
    unsigned id, reply_id, node;
} opts;

static void head(const can_frame *f, const char *iface, const char *kind)
{
    printf("{\"t_s\": %llu.%06llu, \"iface\": \"%s\", \"can_id\": %u, \"kind\": \"%s\"",
           (unsigned long long)(f->t_us / 1000000u), (unsigned long long)(f->t_us % 1000000u),
           iface, (unsigned)f->id, kind);
}

static void raw(const can_frame *f)
{
    printf(", \"data\": \"");
    for (int i = 0; i < f->len; i++)
        printf("%02X", f->data[i]);
    printf("\"");
}

static void decode_mit(const opts *o, const can_frame *f, const char *iface)
{
    mit_special sp;
    mit_command c;
    mit_reply r;
    if (f->error || f->extended) {
        head(f, iface, f->error ? "error_frame" : "other");
        raw(f);
    } else if (f->id == o->id && mit_is_special(f->data, f->len, &sp)) {
        head(f, iface,
             sp == MIT_SPECIAL_ENTER  ? "enter"
             : sp == MIT_SPECIAL_EXIT ? "exit"
                                      : "zero");
    } else if (f->id == o->id && mit_decode_command(&o->ranges, f->data, f->len, &c)) {
        head(f, iface, "command");
        printf(", \"p_des_rad\": %.6g, \"v_des_rad_s\": %.6g, \"kp\": %.6g, \"kd\": %.6g, "
               "\"t_ff_nm\": %.6g",
               (double)c.p_des_rad, (double)c.v_des_rad_s, (double)c.kp, (double)c.kd,
               (double)c.t_ff_nm);
    } else if (f->id == o->reply_id && mit_decode_reply(&o->ranges, f->data, f->len, &r)) {
        head(f, iface, "reply");
        printf(", \"id\": %u, \"p_rad\": %.6g, \"v_rad_s\": %.6g, \"t_nm\": %.6g", r.id,
               (double)r.p_rad, (double)r.v_rad_s, (double)r.t_nm);
        if (r.has_temp)
            printf(", \"temp_c\": %.6g", (double)r.temp_c);
        if (r.has_error)
            printf(", \"error\": \"%s\"", mit_error_name(r.error));
    } else {
        head(f, iface, "other");
        raw(f);
    }
    printf("}\n");
}

static void decode_cia402(const opts *o, const can_frame *f, const char *iface)
{
    const unsigned node = o->node;
    uint16_t sw, cw;
    int16_t pm;
    int32_t pos, vel;
    uint8_t hb;
    cia402_emcy e;
    if (f->error || f->extended) {
        head(f, iface, f->error ? "error_frame" : "other");
        raw(f);
    } else if (f->id == 0x000 && f->len == 2) {
        head(f, iface, "nmt");
        printf(", \"command\": %u, \"node\": %u", f->data[0], f->data[1]);
    } else if (f->id == 0x080 && f->len == 0) {
        head(f, iface, "sync");
    } else if (f->id == 0x080 + node && cia402_decode_emcy(f->data, f->len, &e)) {
        head(f, iface, "emcy");
        printf(", \"code\": \"0x%04X\", \"error_register\": %u", e.code, e.error_register);
    } else if (f->id == 0x180 + node && cia402_decode_tpdo1(f->data, f->len, &sw, &pm)) {
        head(f, iface, "tpdo1");
        printf(", \"statusword\": \"0x%04X\", \"state\": \"%s\", \"torque_permille\": %d", sw,
               cia402_state_name(cia402_decode_statusword(sw)), pm);
    } else if (f->id == 0x280 + node && cia402_decode_tpdo2(f->data, f->len, &pos, &vel)) {
        head(f, iface, "tpdo2");
        printf(", \"position_counts\": %d, \"velocity_units\": %d", pos, vel);
    } else if (f->id == 0x200 + node && cia402_decode_rpdo1(f->data, f->len, &cw, &pm)) {
        head(f, iface, "rpdo1");
        printf(", \"controlword\": \"0x%04X\", \"target_torque_permille\": %d", cw, pm);
    } else if (f->id >= 0x700 && f->id <= 0x77F && cia402_decode_heartbeat(f->data, f->len, &hb)) {
        head(f, iface, "heartbeat");
        printf(", \"node\": %u, \"nmt_state\": %u", (unsigned)(f->id - 0x700), hb);
    } else if (f->id == 0x600 + node || f->id == 0x580 + node) {
        head(f, iface, f->id == 0x600 + node ? "sdo_request" : "sdo_response");
        raw(f);
    } else {
        head(f, iface, "other");
        raw(f);
    }
    printf("}\n");
}

static int usage(FILE *to, int rc)
{
    fprintf(to,
            "usage: ankle-candecode --driver mit [--model ak80-9] [--ranges v=22.5,...] [--id 1] "
            "[--reply-id 0] [FILE]\n"
            "       ankle-candecode --driver cia402 [--node 1] [FILE]\n"
            "Reads a candump log (FILE or stdin), prints one JSON object per frame.\n");
    return rc;
}

static bool parse_uint(const char *s, unsigned max, unsigned *out)
{
    char *end;
    errno = 0;
    const unsigned long v = s ? strtoul(s, &end, 0) : 0;
    if (!s || errno || end == s || *end || v > max)
        return false;
    *out = (unsigned)v;
    return true;
}

int main(int argc, char **argv)
{
    opts o = {.id = 1, .reply_id = 0, .node = 1};
    const char *driver = NULL, *file = NULL, *ranges = NULL;
    mit_model model = MIT_AK80_9;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0)
            return usage(stdout, 0);
        if (strcmp(a, "--driver") == 0 && v) {
            driver = v;
            i++;
        } else if (strcmp(a, "--model") == 0 && v) {
            if (!mit_model_from_name(v, &model)) {
                fprintf(stderr,
                        "ankle-candecode: unknown model '%s' (ak80-9, ak70-10, ak10-9, "
                        "ak60-6, ak80-6, ak80-64)\n",
                        v);
                return 2;
            }
            i++;
        } else if ((strcmp(a, "--id") == 0 || strcmp(a, "--reply-id") == 0) && v) {
            if (!parse_uint(v, 0x7FF, a[2] == 'i' ? &o.id : &o.reply_id)) {
                fprintf(stderr, "ankle-candecode: %s needs an 11-bit ID, got '%s'\n", a, v);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--ranges") == 0 && v) {
            ranges = v;
            i++;
        } else if (strcmp(a, "--node") == 0 && v) {
            if (!parse_uint(v, 127, &o.node) || o.node == 0) {
                fprintf(stderr, "ankle-candecode: --node needs 1..127, got '%s'\n", v);
                return 2;
            }
            i++;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "ankle-candecode: unknown option %s\n", a);
            return usage(stderr, 2);
        } else {
            file = a;
        }
    }
    if (!driver || (strcmp(driver, "mit") != 0 && strcmp(driver, "cia402") != 0)) {
        fprintf(stderr, "ankle-candecode: --driver mit or --driver cia402 is required\n");
        return usage(stderr, 2);
    }
    o.cia402 = strcmp(driver, "cia402") == 0;
    o.ranges = *mit_model_ranges(model);
    char err[200];
    if (ranges && !mit_ranges_override(&o.ranges, ranges, err, sizeof err)) {
        fprintf(stderr, "ankle-candecode: --ranges %s: %s\n", ranges, err);
        return 2;
    }
    FILE *in = stdin;
    const char *name = "<stdin>";
    if (file && strcmp(file, "-") != 0) {
        in = fopen(file, "r");
        if (!in) {
            fprintf(stderr, "ankle-candecode: %s: %s\n", file, strerror(errno));
            return 1;
        }
        name = file;
    }
    char line[256];
    long lineno = 0;
    int bad = 0;
    while (fgets(line, sizeof line, in)) {
        lineno++;
        const size_t len = strlen(line);
        if (len == 0 || line[0] == '\n' || line[0] == '#')
            continue;
        can_frame f;
        char iface[CANDUMP_IFACE_MAX];
        if (!candump_parse(line, len, &f, iface)) {
            fprintf(stderr, "%s:%ld: error: not a candump line\n", name, lineno);
            bad++;
            continue;
        }
        if (o.cia402)
            decode_cia402(&o, &f, iface);
        else
            decode_mit(&o, &f, iface);
    }
    if (in != stdin)
        fclose(in);
    return bad ? 1 : 0;
}
