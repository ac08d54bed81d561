/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The active profile's guard: validated in full once, when the controller
 * first sees it, then watched for corruption in memory against an inverted
 * copy of its bytes, one slice per cycle.
 *
 * Sealing (the first cycle with a new profile pointer or a new hardware
 * torque limit: a boot, a profile swap): prof_validate, and the guarded
 * bytes copied, each word inverted. Every other cycle: one slice of
 * GUARD_SLICE_WORDS words, each compared with its inverted copy. Any
 * change of any bit is a mismatch, and so is a change of the copy; an
 * inverted copy also differs from a profile and its copy both zeroed or
 * both set.
 *
 * Guarded bytes: everything the controller reads, from `mode` to the end of
 * prof_profile (units, body mass, the patterns, both PD schedules, the
 * limits, and the padding among them); the name and description are text
 * for people and are not guarded.
 *
 * Detection bound: a change is seen within GUARD_SLICES cycles of the
 * write (the slice holding it comes round once every GUARD_SLICES cycles),
 * and from then the guard stays failed until a new profile is sealed. Until
 * it is seen, the limits the output stage clamps to are still checked every
 * cycle (safe_check), no PD segment outside the array is read (pd_lookup),
 * each pattern adds between 0 and its peak (rf_sum), a non-finite request
 * latches SAFE_F_NONFINITE and a negative gain SAFE_F_PROFILE (safe_output):
 * the torque stays finite and within min(profile, hardware limit).
 */
#ifndef CONTROL_GUARD_H
#define CONTROL_GUARD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "profile.h"

#define GUARD_FIRST_BYTE  offsetof(prof_profile, mode)
#define GUARD_WORDS       ((sizeof(prof_profile) - GUARD_FIRST_BYTE) / 4)
#define GUARD_SLICE_WORDS 8
#define GUARD_SLICES      ((int)((GUARD_WORDS + GUARD_SLICE_WORDS - 1) / GUARD_SLICE_WORDS))

typedef struct {
    const prof_profile *prof; /* the profile sealed; NULL before the first */
    float hw_torque_max_nm;   /* the limit it was validated against */
    uint32_t inverted[GUARD_WORDS];
    uint8_t next; /* the slice compared next cycle */
    bool ok;      /* valid when sealed, every slice matched since */
} prof_guard;

void guard_init(prof_guard *g);

/* One cycle: seal p if it is not the profile sealed (or the limit changed),
 * else compare one slice. True while p is valid and unchanged. NULL is
 * false. */
bool guard_check(prof_guard *g, const prof_profile *p, float hw_torque_max_nm);

#endif
