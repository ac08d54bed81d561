/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/output.h"

#include <errno.h>
#include <string.h>

int output_close(FILE *f, const char *name, char *err, size_t n)
{
    if (!f)
        return 0;
    int why = 0; /* errno of the failure, or -1 for an earlier failed write */
    errno = 0;
    if (fflush(f) != 0)
        why = errno ? errno : -1;
    else if (ferror(f))
        why = -1;
    errno = 0;
    if (fclose(f) != 0 && why == 0)
        why = errno ? errno : -1;
    if (why == 0)
        return 0;
    snprintf(err, n, "cannot write %s: %s", name, why > 0 ? strerror(why) : "a write failed");
    return -1;
}

int output_close_stdout(const char *program)
{
    char err[300];
    if (output_close(stdout, OUT_STDOUT_NAME, err, sizeof err) == 0)
        return 0;
    fprintf(stderr, "%s: %s\n", program, err);
    return -1;
}
