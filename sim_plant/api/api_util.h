/* SPDX-License-Identifier: Apache-2.0 */
/* Inside libankle only: the error message helper of sim_plant/api/ankle_api.h. */
#ifndef API_API_UTIL_H
#define API_API_UTIL_H

#include <stddef.h>

/* printf into err[0..err_len) when err is not NULL and err_len > 0. */
void api_error(char *err, size_t err_len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
