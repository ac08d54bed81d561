/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/profile_mailbox.h"

void pmb_init(profile_mailbox *m)
{
    atomic_init(&m->state, PMB_EMPTY);
    m->result = PROF_OK;
}

bool pmb_offer(profile_mailbox *m, const prof_profile *p)
{
    if (atomic_load_explicit(&m->state, memory_order_acquire) != PMB_EMPTY)
        return false;
    m->slot = *p;
    atomic_store_explicit(&m->state, PMB_FULL, memory_order_release);
    return true;
}

bool pmb_take(profile_mailbox *m, fw_state *fw)
{
    if (atomic_load_explicit(&m->state, memory_order_acquire) != PMB_FULL)
        return false;
    m->result = fw_stage_profile(fw, &m->slot);
    atomic_store_explicit(&m->state, PMB_DONE, memory_order_release);
    return true;
}

bool pmb_result(profile_mailbox *m, prof_error *result)
{
    if (atomic_load_explicit(&m->state, memory_order_acquire) != PMB_DONE)
        return false;
    *result = m->result;
    atomic_store_explicit(&m->state, PMB_EMPTY, memory_order_release);
    return true;
}
