/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: ankle-candecode's core on any input. Every line it
 * prints loads back with jansson's json_loads as an object with t_s,
 * iface, can_id and kind ("dir" rx or tx if any, a remote frame's DLC
 * 0..8 and no data); it prints no more lines than the input has; it
 * never fails to write to memory. The first byte picks the driver and the
 * IDs, so both decoders see frames addressed to them. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/host/candecode.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* "dir" is absent, "rx" or "tx"; a remote frame has a DLC of 0..8 and no data. */
static void check_dir_and_remote(const json_t *j)
{
    const json_t *dir = json_object_get(j, "dir");
    if (dir && (!json_is_string(dir) || (strcmp(json_string_value(dir), "rx") != 0 &&
                                         strcmp(json_string_value(dir), "tx") != 0)))
        abort();
    if (strcmp(json_string_value(json_object_get(j, "kind")), "remote") != 0)
        return;
    const json_t *dlc = json_object_get(j, "dlc");
    if (!json_is_integer(dlc) || json_integer_value(dlc) < 0 ||
        json_integer_value(dlc) > HAL_CAN_MAX_DLEN || json_object_get(j, "data"))
        abort();
}

static void check_output(char *text, size_t n, size_t max_lines)
{
    size_t lines = 0;
    char *line = text;
    for (char *nl; (nl = memchr(line, '\n', n - (size_t)(line - text))); line = nl + 1) {
        *nl = '\0';
        json_error_t jerr;
        json_t *j = json_loads(line, 0, &jerr);
        if (!j || !json_is_real(json_object_get(j, "t_s")) ||
            !json_is_string(json_object_get(j, "iface")) ||
            !json_is_integer(json_object_get(j, "can_id")) ||
            !json_is_string(json_object_get(j, "kind")))
            abort();
        check_dir_and_remote(j);
        json_decref(j);
        lines++;
    }
    if (line != text + n || lines > max_lines)
        abort(); /* every line ends with a newline */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2)
        return 0;
    candecode_options o = {
        .cia402 = data[0] & 1, .id = data[0] >> 4, .reply_id = 0, .node = 1 + (data[0] >> 1 & 7)};
    o.ranges = *mit_model_ranges(MIT_AK80_9);
    FILE *in = fmemopen((void *)(data + 1), size - 1, "r");
    char *text = NULL, *errs_text = NULL;
    size_t n = 0, errs_n = 0;
    FILE *out = open_memstream(&text, &n), *errs = open_memstream(&errs_text, &errs_n);
    if (!in || !out || !errs)
        abort();
    const long bad = candecode_decode_log(&o, in, "fuzz", out, errs);
    fclose(in);
    fclose(out);
    fclose(errs);
    size_t lines = 1;
    for (size_t i = 1; i < size; i++)
        lines += data[i] == '\n';
    if (bad < 0)
        abort();
    check_output(text, n, lines);
    free(text);
    free(errs_text);
    return 0;
}
