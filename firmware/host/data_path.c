/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/data_path.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* The folder above the running program's, e.g. /src/ankle-ctl for /src/ankle-ctl/build/ankle-sil.
 */
static int program_root(char *out, size_t n)
{
    char exe[PATH_MAX];
    const ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k <= 0)
        return -1;
    exe[k] = '\0';
    for (int up = 0; up < 2; up++) {
        char *slash = strrchr(exe, '/');
        if (!slash)
            return -1;
        *slash = '\0';
    }
    return snprintf(out, n, "%s", exe[0] ? exe : "/") < (int)n ? 0 : -1;
}

static int try_in(const char *dir, const char *rel, char *out, size_t n)
{
    const int k = snprintf(out, n, "%s/%s", dir, rel);
    return k > 0 && (size_t)k < n && access(out, R_OK) == 0 ? 0 : -1;
}

int data_path(const char *rel, char *out, size_t n)
{
    char root[PATH_MAX];
    if (program_root(root, sizeof root) == 0 && try_in(root, rel, out, n) == 0)
        return 0;
#ifdef ANKLE_CTL_DATADIR
    if (try_in(ANKLE_CTL_DATADIR, rel, out, n) == 0)
        return 0;
#endif
    snprintf(out, n, "%s", rel);
    return -1;
}
