/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/candecode.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hal/candump.h"
#include "hal/motor_cia402.h"
#include "firmware/host/json_out.h"

#define US_PER_S           1000000u
#define VALUE_DIGITS       6 /* decoded physical values: the codecs quantise to 12..16 bits */
#define EPOCH_SECONDS_FROM 1000000000ull /* 10 digits of seconds: 16 significant in all */
#define T_S_PRECISION_LONG 16

/* j with key set to v (consumed); on failure both are released and NULL returned. */
static json_t *set(json_t *j, const char *key, json_t *v)
{
    if (!j || !v || json_object_set_new(j, key, v) != 0) {
        json_decref(j);
        json_decref(v);
        return NULL;
    }
    return j;
}

/* iface, can_id, kind and the direction if the line had one. */
static json_t *head(const candump_record *r, const char *kind)
{
    json_t *j = json_pack("{s:o, s:I, s:s}", "iface", json_out_str(r->iface), "can_id",
                          (json_int_t)r->frame.id, "kind", kind);
    if (r->dir != CANDUMP_DIR_NONE)
        j = set(j, "dir", json_string(r->dir == CANDUMP_DIR_RX ? "rx" : "tx"));
    return j;
}

/* The head and the payload as hex, for frames without a decoder. */
static json_t *raw(const candump_record *r, const char *kind)
{
    static const char hex[] = "0123456789ABCDEF";
    const can_frame *f = &r->frame;
    char text[2 * HAL_CAN_MAX_DLEN + 1];
    int k = 0;
    for (int i = 0; i < f->len && i < HAL_CAN_MAX_DLEN; i++) {
        text[k++] = hex[f->data[i] >> 4];
        text[k++] = hex[f->data[i] & 0xF];
    }
    text[k] = '\0';
    return set(head(r, kind), "data", json_string(text));
}

/* Error and remote frames are what they are for either driver: no data to
 * decode (a remote frame's DLC is the length it asks for); neither decoder
 * knows an extended frame. */
static bool undecodable(const can_frame *f)
{
    return f->error || f->remote || f->extended;
}

static json_t *undecoded(const candump_record *r)
{
    if (r->frame.error)
        return raw(r, "error_frame");
    if (r->frame.remote)
        return set(head(r, "remote"), "dlc", json_integer(r->frame.len));
    return raw(r, "other");
}

static json_t *val(float v)
{
    return json_out_sig((double)v, VALUE_DIGITS);
}

static json_t *mit_reply_fields(const mit_reply *r)
{
    json_t *j = json_pack("{s:I, s:o, s:o, s:o}", "id", (json_int_t)r->id, "p_rad", val(r->p_rad),
                          "v_rad_s", val(r->v_rad_s), "t_nm", val(r->t_nm));
    if (r->has_temp)
        j = set(j, "temp_c", val(r->temp_c));
    if (r->has_error)
        j = set(j, "error", json_string(mit_error_name(r->error)));
    return j;
}

static json_t *decode_mit(const candecode_options *o, const candump_record *rec)
{
    const can_frame *f = &rec->frame;
    mit_special sp;
    mit_command c;
    mit_reply r;
    if (undecodable(f))
        return undecoded(rec);
    if (f->id == o->id && mit_is_special(f->data, f->len, &sp))
        return head(rec, sp == MIT_SPECIAL_ENTER  ? "enter"
                         : sp == MIT_SPECIAL_EXIT ? "exit"
                                                  : "zero");
    if (f->id == o->id && mit_decode_command(&o->ranges, f->data, f->len, &c))
        return json_out_merge(head(rec, "command"),
                              json_pack("{s:o, s:o, s:o, s:o, s:o}", "p_des_rad", val(c.p_des_rad),
                                        "v_des_rad_s", val(c.v_des_rad_s), "kp", val(c.kp), "kd",
                                        val(c.kd), "t_ff_nm", val(c.t_ff_nm)));
    if (f->id == o->reply_id && mit_decode_reply(&o->ranges, f->data, f->len, &r))
        return json_out_merge(head(rec, "reply"), mit_reply_fields(&r));
    return raw(rec, "other");
}

static json_t *hex16(uint16_t v)
{
    char text[8];
    snprintf(text, sizeof text, "0x%04X", (unsigned)v);
    return json_string(text);
}

static json_t *decode_cia402(const candecode_options *o, const candump_record *r)
{
    const can_frame *f = &r->frame;
    const unsigned node = o->node;
    uint16_t sw, cw;
    int16_t pm;
    int32_t pos, vel;
    uint8_t hb;
    cia402_emcy e;
    if (undecodable(f))
        return undecoded(r);
    if (f->id == CIA402_COB_NMT && f->len == 2)
        return json_out_merge(head(r, "nmt"),
                              json_pack("{s:i, s:i}", "command", f->data[0], "node", f->data[1]));
    if (f->id == CIA402_COB_SYNC && f->len == 0)
        return head(r, "sync");
    if (f->id == CIA402_COB_EMCY + node && cia402_decode_emcy(f->data, f->len, &e))
        return json_out_merge(head(r, "emcy"), json_pack("{s:o, s:i}", "code", hex16(e.code),
                                                         "error_register", e.error_register));
    if (f->id == CIA402_COB_TPDO1 + node && cia402_decode_tpdo1(f->data, f->len, &sw, &pm))
        return json_out_merge(head(r, "tpdo1"),
                              json_pack("{s:o, s:s, s:i}", "statusword", hex16(sw), "state",
                                        cia402_state_name(cia402_decode_statusword(sw)),
                                        "torque_permille", pm));
    if (f->id == CIA402_COB_TPDO2 + node && cia402_decode_tpdo2(f->data, f->len, &pos, &vel))
        return json_out_merge(head(r, "tpdo2"),
                              json_pack("{s:I, s:I}", "position_counts", (json_int_t)pos,
                                        "velocity_units", (json_int_t)vel));
    if (f->id == CIA402_COB_RPDO1 + node && cia402_decode_rpdo1(f->data, f->len, &cw, &pm))
        return json_out_merge(head(r, "rpdo1"), json_pack("{s:o, s:i}", "controlword", hex16(cw),
                                                          "target_torque_permille", pm));
    if (f->id >= CIA402_COB_HEARTBEAT && f->id <= CIA402_COB_HEARTBEAT + CIA402_NODE_MAX &&
        cia402_decode_heartbeat(f->data, f->len, &hb))
        return json_out_merge(
            head(r, "heartbeat"),
            json_pack("{s:i, s:i}", "node", (int)(f->id - CIA402_COB_HEARTBEAT), "nmt_state", hb));
    if (f->id == CIA402_COB_SDO_RX + node || f->id == CIA402_COB_SDO_TX + node)
        return raw(r, f->id == CIA402_COB_SDO_RX + node ? "sdo_request" : "sdo_response");
    return raw(r, "other");
}

json_t *candecode_frame_fields(const candecode_options *o, const candump_record *r)
{
    return o->cia402 ? decode_cia402(o, r) : decode_mit(o, r);
}

/* jansson prints every real of one dump with the same number of digits.
 * The time stamp needs up to 16 (10 of an epoch time's seconds and 6 of
 * microseconds), the decoded values 6, and at 16 digits a value such as
 * 9.95 would print as 9.949999999999999. So the line is the time stamp,
 * dumped alone at the digits it needs, and the fields, each dumped by
 * jansson without its braces (JSON_EMBED) into one object. */
int candecode_write_frame(FILE *out, const can_frame *f, const json_t *fields)
{
    if (!fields || f->t_us >= CANDECODE_T_US_LIMIT)
        return -1;
    const unsigned long long sec = f->t_us / US_PER_S, usec = f->t_us % US_PER_S;
    char text[32];
    snprintf(text, sizeof text, "%llu.%06llu", sec, usec);
    /* the double nearest the decimal: printed with its digits, it reads back as the decimal */
    json_t *t = json_pack("{s:f}", "t_s", strtod(text, NULL));
    const size_t digits = sec >= EPOCH_SECONDS_FROM ? T_S_PRECISION_LONG : JSON_OUT_PRECISION;
    const int rc = fputc('{', out) == EOF ||
                           json_out_write(out, t, JSON_EMBED | JSON_REAL_PRECISION(digits)) != 0 ||
                           fputs(", ", out) == EOF ||
                           json_out_write(out, fields, JSON_EMBED) != 0 || fputs("}\n", out) == EOF
                       ? -1
                       : 0;
    json_decref(t);
    return rc;
}

static bool skipped(const char *line, size_t len)
{
    return len == 0 || line[0] == '\n' || line[0] == '#';
}

/* One line (number lineno of `name`): 1 if refused (reported on errs), 0 if
 * decoded or skipped, -1 if the output could not be written. */
static int decode_line(const candecode_options *o, const char *line, size_t len, bool too_long,
                       const char *name, long lineno, FILE *out, FILE *errs)
{
    if (skipped(line, len))
        return 0;
    if (too_long) {
        fprintf(errs, "%s:%ld: error: line longer than %d bytes: not a candump line\n", name,
                lineno, CANDUMP_LINE_MAX - 1);
        return 1;
    }
    candump_record r;
    const candump_error e = candump_parse(line, len, &r);
    if (e != CANDUMP_OK) {
        fprintf(errs, "%s:%ld: error: not a candump line: %s\n", name, lineno,
                candump_error_text(e));
        return 1;
    }
    const can_frame f = r.frame;
    if (f.t_us >= CANDECODE_T_US_LIMIT) {
        fprintf(errs,
                "%s:%ld: error: time stamp %llu.%06llu s is beyond 4294967295.999999 s: a JSON "
                "number cannot carry it to the microsecond\n",
                name, lineno, (unsigned long long)(f.t_us / US_PER_S),
                (unsigned long long)(f.t_us % US_PER_S));
        return 1;
    }
    json_t *fields = candecode_frame_fields(o, &r);
    const int rc = candecode_write_frame(out, &f, fields);
    json_decref(fields);
    if (rc != 0)
        fprintf(errs, "%s:%ld: error: cannot write the decoded frame: %s\n", name, lineno,
                fields ? strerror(errno) : "out of memory");
    return rc;
}

long candecode_decode_log(const candecode_options *o, FILE *in, const char *name, FILE *out,
                          FILE *errs)
{
    char line[CANDUMP_LINE_MAX];
    long lineno = 0, bad = 0;
    for (;;) {
        size_t len;
        errno = 0;
        const candump_line_status st = candump_read_line(in, line, sizeof line, &len);
        if (st == CANDUMP_LINE_EOF)
            return bad;
        lineno++;
        if (st == CANDUMP_LINE_ERROR) {
            fprintf(errs, "%s:%ld: error: cannot read: %s\n", name, lineno,
                    errno ? strerror(errno) : "read error");
            return -1;
        }
        const int rc =
            decode_line(o, line, len, st == CANDUMP_LINE_TOO_LONG, name, lineno, out, errs);
        if (rc < 0)
            return -1;
        bad += rc;
    }
}
