/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-candecode: read a candump log (file or stdin) and print one JSON
 * object per frame with the decoded fields of the chosen driver. The log
 * may come from ankle-fw or ankle-sil, `candump -L` (with -x, several
 * interfaces, -t z) or python-can's CanutilsLogWriter (hal/candump.h).
 *   ankle-candecode --driver mit --model ak80-9 [--id 1] [--reply-id 0] [FILE]
 *   ankle-candecode --driver cia402 [--node 1] [FILE]
 * JSON Lines, written with jansson (firmware/host/candecode.h): every object has
 * t_s (seconds, exact to the microsecond), iface, can_id and kind. Fields
 * carry units: p_des_rad, v_des_rad_s, kp, kd, t_ff_nm for MIT commands;
 * id, p_rad, v_rad_s, t_nm, temp_c, error for replies; "kind" says which
 * ("remote" with "dlc" for a remote frame, "error_frame" with its data); a
 * line with a direction has "dir": "rx" or "tx".
 * Values are rounded to 6 significant digits; one that is not finite is
 * null. A line that is not a frame (malformed, too long, a time stamp from
 * 2^32 s on) is reported on stderr as FILE:LINE with the reason and makes
 * the exit status 1; the other lines are still decoded. Output that
 * cannot be written (a full disk, /dev/full) is an error too: a message
 * and exit status 1.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/candecode.h"
#include "firmware/host/cli_opt.h"
#include "firmware/host/output.h"

static const char usage_text[] =
    "usage: ankle-candecode --driver mit [--model ak80-9] [--ranges v=22.5,...] [--id 1] "
    "[--reply-id 0] [FILE]\n"
    "       ankle-candecode --driver cia402 [--node 1] [FILE]\n"
    "Reads a candump log (FILE or stdin), prints one JSON object per frame.\n"
    "Exit status: 0 every line decoded, 1 a line refused or a read/write error, 2 usage.\n";

static int usage(FILE *to, int rc)
{
    fputs(usage_text, to);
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
    candecode_options o = {.id = 1, .reply_id = 0, .node = 1};
    const char *driver = NULL, *file = NULL, *ranges = NULL;
    mit_model model = MIT_AK80_9;
    const int asked = cli_help_version(argc, argv, "ankle-candecode", usage_text);
    if (asked >= 0)
        return asked;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0) {
            usage(stdout, 0);
            return output_close_stdout("ankle-candecode") == 0 ? 0 : 1;
        }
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
            if (!parse_uint(v, HAL_CAN_SFF_MASK, a[2] == 'i' ? &o.id : &o.reply_id)) {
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
    const long bad = candecode_decode_log(&o, in, name, stdout, stderr);
    if (in != stdin)
        fclose(in);
    const int out_rc = output_close_stdout("ankle-candecode");
    return bad != 0 || out_rc != 0 ? 1 : 0;
}
