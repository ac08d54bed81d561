/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the ankle-tune objective loader must never crash, leak
 * or read out of bounds, and what it accepts must hold the ranges its
 * schema promises (profiles/objectives/README.md). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sim_plant/tune/tune_objective.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_accepted(const tune_objective *o)
{
    const tune_optimiser *p = &o->opt;
    if (!o->name[0] || !(o->speed_m_s >= 0.1 && o->speed_m_s <= 3.0) ||
        !(o->evaluation_s >= 1.0 && o->evaluation_s <= 600.0) || o->n_conditions < 0 ||
        o->n_conditions > TUNE_MAX_CONDITIONS || p->seeds < 1 || p->seeds > TUNE_MAX_SEEDS ||
        p->generations < 1 || p->rounds < 1 || p->population == 1 || p->population < 0 ||
        !(p->sigma > 0.0) ||
        !(o->moves.timing || o->moves.peaks || o->moves.pd || o->moves.walker) ||
        o->bounds.min_net_work_j_per_stride > o->bounds.max_net_work_j_per_stride)
        abort();
    for (int t = 0; t < TUNE_TERMS; t++)
        if (!(o->weight[t] >= 0.0 && isfinite(o->weight[t])))
            abort();
    for (int c = 0; c < o->n_conditions; c++)
        if ((unsigned)o->condition[c].term >= TUNE_TERMS || !(o->condition[c].share > 0.0))
            abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tune_objective o;
    sy_error err;
    if (tune_objective_load_buffer("fuzz", (const char *)data, size, &o, &err) == 0)
        check_accepted(&o);
    return 0;
}
