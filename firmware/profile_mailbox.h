/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Hand-over of a loaded profile from a background thread (which reads,
 * parses and validates the file) to the control tick, without a lock the
 * tick could wait on. One slot, three states, each moved by one side only:
 *
 *   EMPTY --offer (loader)--> FULL --take (tick)--> DONE --result (loader)--> EMPTY
 *
 * pmb_take runs in the tick's thread between ticks: it stages the profile
 * with fw_stage_profile (validated again; applied at the next heel strike or
 * outside ACTIVE) and records the outcome. It never blocks and does a
 * bounded amount of work (one copy and one validation).
 */
#ifndef FIRMWARE_PROFILE_MAILBOX_H
#define FIRMWARE_PROFILE_MAILBOX_H

#include <stdatomic.h>
#include <stdbool.h>

#include "firmware/fw.h"

typedef enum { PMB_EMPTY, PMB_FULL, PMB_DONE } pmb_slot_state;

typedef struct {
    prof_profile slot;
    _Atomic int state; /* pmb_slot_state */
    prof_error result; /* written by take before DONE, read by the loader after */
} profile_mailbox;

void pmb_init(profile_mailbox *m);

/* Loader: put p in the slot. False when the tick has not yet taken the
 * previous one, or its result has not been collected (p is not copied). */
bool pmb_offer(profile_mailbox *m, const prof_profile *p);

/* Tick thread: stage a waiting profile. True when one was taken. */
bool pmb_take(profile_mailbox *m, fw_state *fw);

/* Loader: the outcome of a taken profile; frees the slot. False while
 * nothing has been taken. */
bool pmb_result(profile_mailbox *m, prof_error *result);

#endif
