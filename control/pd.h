/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Impedance (PD) law with gains scheduled over the gait phase:
 *   tau_pd = kp * (theta_ref - theta) + kd * (omega_ref - omega)
 *
 * A schedule is an ordered list of segments with strictly increasing
 * phase_start in [0, 1). It is piecewise constant and periodic: segment i
 * holds from its phase_start up to the next segment's phase_start, and the
 * last segment holds through the end of the stride and on, after the wrap,
 * up to the first segment's phase_start. So there are no gaps between
 * segments and no interpolation: a gain changes in one step at a boundary.
 */
#ifndef CONTROL_PD_H
#define CONTROL_PD_H

#include <stdbool.h>
#include <stdint.h>

#define PD_MAX_SEGMENTS 8

typedef struct {
    float phase_start;     /* [0, 1) */
    float kp_nm_per_rad;   /* >= 0 */
    float kd_nm_s_per_rad; /* >= 0 */
    float theta_ref_rad;   /* ankle angle, plantarflexion positive */
    float omega_ref_rad_s; /* usually 0 */
} pd_segment;

typedef struct {
    uint8_t n; /* 1..PD_MAX_SEGMENTS */
    pd_segment seg[PD_MAX_SEGMENTS];
} pd_schedule;

/* True when every field is finite, gains are >= 0 and phase_start is in [0, 1). */
bool pd_segment_valid(const pd_segment *s);

/* True when 1 <= n <= PD_MAX_SEGMENTS, every segment is valid and the
 * phase_start values increase strictly. */
bool pd_schedule_valid(const pd_schedule *s);

/* The segment in force at phase (taken modulo 1). The schedule must be
 * valid; a non-finite phase selects the first segment. */
const pd_segment *pd_lookup(const pd_schedule *s, float phase);

/* PD torque in N*m for the joint angle (rad) and velocity (rad/s). */
float pd_torque_nm(const pd_segment *g, float theta_rad, float omega_rad_s);

#endif
