/* SPDX-License-Identifier: Apache-2.0 */
#include "guard.h"

_Static_assert(offsetof(prof_profile, mode) % 4 == 0 && sizeof(prof_profile) % 4 == 0,
               "the guarded bytes are whole, aligned words");
_Static_assert(GUARD_SLICES <= 13, "control/safety.h states the detection bound: 13 cycles");

/* The profile read as words: an lvalue of this type may alias any object. */
typedef uint32_t __attribute__((may_alias)) guard_word;

static const guard_word *guarded(const prof_profile *p)
{
    return (const guard_word *)(const void *)((const unsigned char *)p + GUARD_FIRST_BYTE);
}

void guard_init(prof_guard *g)
{
    g->prof = NULL;
    g->hw_torque_max_nm = 0.0f;
    for (size_t i = 0; i < GUARD_WORDS; i++)
        g->inverted[i] = 0;
    g->next = 0;
    g->ok = false;
}

static bool seal(prof_guard *g, const prof_profile *p, float hw_torque_max_nm)
{
    int where;
    const guard_word *w = guarded(p);
    g->prof = p;
    g->hw_torque_max_nm = hw_torque_max_nm;
    for (size_t i = 0; i < GUARD_WORDS; i++)
        g->inverted[i] = ~w[i];
    g->next = 0;
    g->ok = prof_validate(p, hw_torque_max_nm, &where) == PROF_OK;
    return g->ok;
}

static bool slice_matches(const prof_guard *g, const prof_profile *p, size_t slice)
{
    const guard_word *w = guarded(p);
    const size_t from = slice * GUARD_SLICE_WORDS;
    const size_t to =
        from + GUARD_SLICE_WORDS < GUARD_WORDS ? from + GUARD_SLICE_WORDS : GUARD_WORDS;
    uint32_t diff = 0;
    for (size_t i = from; i < to; i++)
        diff |= w[i] ^ ~g->inverted[i];
    return diff == 0;
}

bool guard_check(prof_guard *g, const prof_profile *p, float hw_torque_max_nm)
{
    if (p == NULL) {
        g->prof = NULL;
        g->ok = false;
        return false;
    }
    if (p != g->prof || hw_torque_max_nm != g->hw_torque_max_nm)
        return seal(g, p, hw_torque_max_nm);
    if (!g->ok)
        return false;
    g->ok = slice_matches(g, p, g->next);
    g->next = (uint8_t)((g->next + 1) % GUARD_SLICES);
    return g->ok;
}
