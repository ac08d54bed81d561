/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The walker's page of the SIL report (walker.svg): joint angles and ground
 * forces over the gait cycle against Bovi 2011 (mean +- SD), the intact
 * and residual legs' excitations, and a stick figure at a few instants of
 * the last stride.
 */
#ifndef SIM_PLANT_WALKER_REPORT_H
#define SIM_PLANT_WALKER_REPORT_H

#include <stddef.h>

#include "sim_plant/walker/patient.h"

#define WALKER_REPORT_SNAPSHOTS 5

/* A pose to draw: joint centres and the foot's heel and toe, world metres. */
typedef struct {
    bool valid;
    double phase;
    double head[2], hip[2], knee[2][2], ankle[2][2], heel[2][2], toe[2][2];
} walker_report_pose;

void walker_report_capture(walker_report_pose *pose, const patient_state *s,
                           const patient_params *p, double phase);

/* Write walker.svg to path; 0, or -1 with "cannot write PATH: REASON" in err. */
int walker_report_write_svg(const char *path, const patient_state *s, const patient_params *p,
                            const walker_report_pose *poses, int n_poses, const char *title,
                            char *err, size_t err_n);

#endif
