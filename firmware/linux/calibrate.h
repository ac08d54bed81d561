/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The calibration commands of the bench, run before a person stands on the
 * ankle (the routine is README.md, "Deploying on an ankle"). Both bring the
 * drive up with no feedback gain at all (the joint is passive: nothing is
 * commanded that the direction test has not cleared) and end with the
 * drive's exit command; SIGINT or SIGTERM ends them early the same way.
 *
 *   ankle-fw zero [--config FILE]
 *       Take the present pose as the joint's zero (hold the ankle at neutral:
 *       foot flat, shank vertical). MIT: the drive's own zero command, then
 *       transmission.zero_deg set to 0 in FILE if it was not. CiA 402: the
 *       drive's position stays; its present reading becomes
 *       transmission.zero_deg in FILE (required). Prints the joint angle
 *       before and after, and fails (exit 5) unless it reads 0 afterwards
 *       (within CALIBRATE_ZERO_TOLERANCE_DEG).
 *   ankle-fw monitor [--duration S]
 *       Ten lines a second of what the firmware would see: time, joint angle,
 *       velocity, load, the drive's torque, temperature, for S seconds (10 by
 *       default). For the checks by hand: pressing the toe down reads as
 *       plantarflexion (angle up), standing on the foot reads about the body
 *       weight, the foot in the air about 0 N.
 */
#ifndef FIRMWARE_LINUX_CALIBRATE_H
#define FIRMWARE_LINUX_CALIBRATE_H

#include <signal.h>

#include "firmware/linux/options.h"

#define CALIBRATE_ZERO_TOLERANCE_DEG 0.2
#define CALIBRATE_MONITOR_HZ         10
#define CALIBRATE_MONITOR_DEFAULT_S  10.0

int fw_zero_command(const fw_options *o, const sigset_t *stop_signals);
int fw_monitor_command(const fw_options *o, const sigset_t *stop_signals);

#endif
