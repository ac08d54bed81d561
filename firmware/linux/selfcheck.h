/* SPDX-License-Identifier: Apache-2.0 */
/*
 * `ankle-fw selfcheck`: what must be true before a person stands on the
 * ankle, checked on the hardware with the device configuration, one line
 * per item, PASS or FAIL with what was measured:
 *
 *   drive        the drive answers on the configured ID within the
 *                calibration timeout (otherwise: what was heard instead)
 *   encoder      finite angle inside the drive's range, no field at its
 *                end code, the joint at rest (|velocity| < 0.5 rad/s), no
 *                gap in the replies beyond max_driver_age_cycles
 *   load cell    its frames arrive (no gap beyond the configured freshness
 *                limit, max_load_age_cycles) and it reads near
 *                zero unloaded (|load| < SELFCHECK_UNLOADED_MAX_N); --tare
 *                takes the offset into the configuration file (re-signed),
 *                refused beyond half the participant's body weight
 *   temperature  below the configured limit (MIT); a CiA 402 drive does not
 *                report it: no EMCY heard during the check
 *   direction    under a small test torque (SELFCHECK_TEST_TORQUE_NM in
 *                plantarflexion, ramped over 50 ms, at most 400 ms, stopped
 *                as soon as the joint moved 1 deg, or at 10 deg or 2 rad/s)
 *                the encoder counts the way the torque turns the joint: a
 *                polarity mismatch between them would make the PD law
 *                positive feedback. Needs the foot free (in the air); a
 *                blocked joint fails as "did not move". A drive mounted the
 *                other way round flips torque and encoder together, which no
 *                test torque can see: the calibration routine (README,
 *                Deploying) checks that pressing the toe down reads as
 *                plantarflexion.
 *   bus          no error frame beyond information (hal/can_error.h: a
 *                return to error-active, a lost arbitration), no refused
 *                or failed send once the drive
 *                answered (before, a send to an absent drive may fail)
 * Until the direction test passed it commands no feedback gain at all (with
 * the encoder reversed, damping is itself positive feedback); after it, the
 * safe damping. It ends with 50 ms of that and the drive's exit command. The
 * test torque is the only torque it commands.
 * Exit status 0 when every item passed, 5 otherwise (1: set-up error).
 */
#ifndef FIRMWARE_LINUX_SELFCHECK_H
#define FIRMWARE_LINUX_SELFCHECK_H

#include <signal.h>

#include "firmware/linux/options.h"

#define SELFCHECK_TEST_TORQUE_NM 3.0f
#define SELFCHECK_MOVED_DEG      1.0f
#define SELFCHECK_UNLOADED_MAX_N 50.0f
#define SELFCHECK_EXIT_FAILED    5

/* SIGINT or SIGTERM (stop_signals, blocked) ends it early, the drive left
 * in damping and its exit command sent. */
int fw_selfcheck_command(const fw_options *o, const sigset_t *stop_signals);

#endif
