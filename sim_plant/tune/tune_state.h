/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-tune's resumable state, DIR/state.tune, replaced atomically after
 * every generation (unless it would be longer than TUNE_STATE_MAX_BYTES, the
 * most a resume reads: then it is removed): where the protocol is (round, generations done in it,
 * the cost the round started from), the best point so far and each seed's
 * best in the round, the progress
 * rows and every seed's CMA-ES state (cmaes_save: doubles as hex floats, so
 * a resumed run continues exactly). A fingerprint of the search space,
 * the objective, the base profile and walker set (their canonical text) and
 * the hardware torque limit refuses a state written for other inputs; the
 * number of rounds and the tolerance may change, and the generations per
 * round while the first round runs (a run goes on for longer). The file
 * ends with the CRC-32 of everything before its last line: a state cut
 * short or changed is refused, and so is any count out of range or a cost
 * or point that is not a number.
 */
#ifndef SIM_PLANT_TUNE_TUNE_STATE_H
#define SIM_PLANT_TUNE_TUNE_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "sim_plant/optim/cmaes.h"
#include "sim_plant/tune/tune_outputs.h"
#include "sim_plant/tune/tune_space.h"

#define TUNE_STATE_MAX_BYTES (256u << 20)

typedef struct {
    uint32_t fingerprint;
    int n, seeds, lambda;
    int round, gen_done; /* generations done in this round */
    int generations;     /* per round, when the state was written */
    double round_before; /* the best cost when the round began */
    double best_cost;
    double best_z[TUNE_MAX_DIM];
    double seed_cost[TUNE_MAX_SEEDS]; /* each seed's best in this round */
    double seed_z[TUNE_MAX_SEEDS][TUNE_MAX_DIM];
} tune_state;

/* What the state must match: the space's numbers and the objective. */
uint32_t tune_fingerprint(const tune_space *s, const tune_objective *o);

/* DIR/state.tune, replaced; 0, or -1 with the reason in err. 1 (the reason in
 * err) when the state would be longer than max_bytes (at most
 * TUNE_STATE_MAX_BYTES, the most tune_state_load reads): nothing is written,
 * and an older DIR/state.tune is removed, so that no resume takes it for
 * this point of the run. */
int tune_state_save(const char *dir, const tune_state *st, const tune_progress *p, cmaes *const *c,
                    size_t max_bytes, char *err, size_t n);
/* Read DIR/state.tune into *st, *p (rows replaced) and c[0..seeds) (new
 * optimisers); want gives the fingerprint, n, seeds, lambda and
 * generations it must have. 0, or -1 with the reason in err (nothing kept). */
int tune_state_load(const char *dir, const tune_state *want, tune_state *st, tune_progress *p,
                    cmaes **c, char *err, size_t n);

#endif
