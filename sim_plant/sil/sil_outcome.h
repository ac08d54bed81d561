/* SPDX-License-Identifier: Apache-2.0 */
/*
 * How a SIL run ended, for scripts that use ankle-sil as an inner loop (a
 * tuner, a parameter sweep): one word, the exit status that says it, and a
 * sentence that says why.
 *
 *   walked  no fault latched and the walker did not fall       exit 0
 *   fault   a controller or firmware fault latched (whatever    exit 3
 *           followed: a fall after the safe state is the fault's)
 *   fell    the walker fell with no fault latched               exit 4
 *
 * (ankle-sil's 1 and 2 stay a set-up error and a usage error.)
 */
#ifndef SIM_PLANT_SIL_SIL_OUTCOME_H
#define SIM_PLANT_SIL_SIL_OUTCOME_H

#include <stddef.h>

#include "sim_plant/sil/sil.h"

typedef enum { SIL_WALKED, SIL_FAULT, SIL_FELL } sil_outcome;

#define SIL_EXIT_WALKED 0
#define SIL_EXIT_FAULT  3
#define SIL_EXIT_FELL   4

sil_outcome sil_outcome_of(const sil_result *r);

/* "walked", "fault", "fell". */
const char *sil_outcome_name(sil_outcome o);

/* The exit status of the table above. */
int sil_outcome_exit(sil_outcome o);

/* Why, in one sentence into buf: the faults by name and the final state,
 * or when the walker fell, or how long it walked. */
void sil_outcome_why(const sil_result *r, char *buf, size_t n);

#endif
