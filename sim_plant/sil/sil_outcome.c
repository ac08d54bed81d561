/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/sil/sil_outcome.h"

#include <stdio.h>
#include <string.h>

#include "control/safety.h"
#include "firmware/fw.h"

sil_outcome sil_outcome_of(const sil_result *r)
{
    if (r->faults != 0 || r->fw_faults != 0)
        return SIL_FAULT;
    return r->walker && r->pt.fell ? SIL_FELL : SIL_WALKED;
}

const char *sil_outcome_name(sil_outcome o)
{
    static const char *const names[] = {
        [SIL_WALKED] = "walked", [SIL_FAULT] = "fault", [SIL_FELL] = "fell"};
    return names[o];
}

int sil_outcome_exit(sil_outcome o)
{
    static const int status[] = {
        [SIL_WALKED] = SIL_EXIT_WALKED, [SIL_FAULT] = SIL_EXIT_FAULT, [SIL_FELL] = SIL_EXIT_FELL};
    return status[o];
}

/* The names of the fault bits set, space-separated. */
static void fault_names(const sil_result *r, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < SAFE_NUM_FAULTS && used < n; i++)
        if (r->faults & (1u << i))
            used += (size_t)snprintf(buf + used, n - used, "%s%s", used ? " " : "",
                                     safe_fault_name(1u << i));
    for (int i = 0; i < FW_NUM_FAULTS && used < n; i++)
        if (r->fw_faults & (1u << i))
            used += (size_t)snprintf(buf + used, n - used, "%s%s", used ? " " : "",
                                     fw_fault_name(1u << i));
}

void sil_outcome_why(const sil_result *r, char *buf, size_t n)
{
    char names[200];
    switch (sil_outcome_of(r)) {
    case SIL_FAULT:
        fault_names(r, names, sizeof names);
        snprintf(buf, n, "faults latched: %s; final state %s%s", names, r->final_mode,
                 r->walker && r->pt.fell ? "; the walker fell afterwards" : "");
        break;
    case SIL_FELL:
        snprintf(buf, n, "the walker fell at %.2f s with no fault latched", r->pt.t_fell_s);
        break;
    case SIL_WALKED:
        snprintf(buf, n, "%.1f s without a fault%s", r->sim_s,
                 r->walker ? " or a fall" : " (bench plant)");
        break;
    }
}
