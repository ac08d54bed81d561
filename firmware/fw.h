/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The firmware core: one fixed-step tick and the device state machine. The
 * same code runs on hardware (firmware/main_linux.c, SocketCAN) and in SIL
 * (sim_plant/sil/sil.c, loopback bus): only the can_port and the clock differ.
 *
 * Tick: read every frame waiting (driver replies, load cell), age the
 * inputs, run the state machine and the controller, send the command, apply
 * a staged profile if allowed, fill the cycle record. No allocation, no
 * blocking, no I/O other than the can_port.
 *
 * States:
 *   BOOT       -> IDLE at the first tick
 *   IDLE       motor off: nothing is sent (the drive's own watchdog keeps it at zero torque)
 *   CALIBRATE  bring the drive up (the driver's start step, which repeats its
 *              enter command at a bounded rate until the drive answers), wait
 *              for calibrate_replies fresh replies, take the joint zero if
 *              asked -> STANDBY. If that has not happened calibrate_timeout_s
 *              after entering CALIBRATE: FAULT with FW_FAULT_BRINGUP (the
 *              counters say what was heard instead)
 *   STANDBY    joint damping (the controller's safe output, not enabled)
 *   ACTIVE     the profile, entered through the controller's soft start
 *   FAULT      latched safe state (damping); leaves only on FW_REQ_RESET once
 *              no fault cause is present, to STANDBY. A bring-up fault is not
 *              reset that way (the drive never came up): FW_REQ_STOP, then
 *              FW_REQ_START calibrates again
 * FW_REQ_STOP from any state sends the drive's stop frames and goes to IDLE.
 * A staged profile replaces the active one only at a heel strike or while
 * not ACTIVE, never mid-stride.
 *
 * CAN error frames are sorted by class (hal/can_error.h): a bus-off, a
 * transceiver or an unclassified controller problem is a comms fault at
 * once; an overrun, a warning or error-passive level, a bus error or a
 * missing ACK is counted and tolerated up to bus_errors_per_s within about
 * one second, beyond which it is a comms fault; a return to error-active or
 * a lost arbitration is only counted. A comms fault is the supervisor's
 * (safe state in the same cycle, latched).
 */
#ifndef FIRMWARE_FW_H
#define FIRMWARE_FW_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "control/controller.h"
#include "hal/can.h"
#include "hal/can_error.h"
#include "hal/loadcell.h"
#include "hal/motor.h"

typedef enum { FW_BOOT, FW_IDLE, FW_CALIBRATE, FW_STANDBY, FW_ACTIVE, FW_FAULT } fw_mode;

typedef enum {
    FW_REQ_NONE,
    FW_REQ_START,    /* IDLE -> CALIBRATE */
    FW_REQ_ACTIVATE, /* STANDBY -> ACTIVE */
    FW_REQ_STANDBY,  /* ACTIVE -> STANDBY */
    FW_REQ_RESET,    /* FAULT -> STANDBY, if the causes are gone */
    FW_REQ_STOP,     /* any -> IDLE */
} fw_request;

typedef struct {
    ctl_config ctl;
    loadcell_config loadcell;
    float rate_hz;
    uint16_t calibrate_replies; /* fresh replies needed before STANDBY */
    bool zero_on_calibrate;     /* take the present angle as the joint zero */
    bool driver_pd;             /* ACTIVE: let the drive close the PD part */
    uint16_t max_tx_full;       /* consecutive refused sends that make a comms fault */
    uint16_t bus_errors_per_s;  /* tolerated error frames (hal/can_error.h) within about 1 s */
    float calibrate_timeout_s;  /* > 0: CALIBRATE longer than this is FW_FAULT_BRINGUP */
} fw_config;

/* Faults of the firmware itself, beside the controller's safe_fault mask. */
typedef enum {
    FW_FAULT_BRINGUP = 1u << 0, /* the drive did not come up within calibrate_timeout_s */
} fw_fault;

#define FW_NUM_FAULTS           1
#define FW_BUS_ERRORS_PER_S     10
#define FW_BUS_ERRORS_MAX_PER_S 1000
#define FW_RATE_MIN_HZ          500
#define FW_RATE_MAX_HZ          2000

/* Short lower-case name of one fw_fault bit ("bringup"), or "unknown". */
const char *fw_fault_name(uint32_t bit);

/* One cycle, for the log. */
typedef struct {
    uint64_t t_us;
    uint64_t cycle;
    fw_mode mode;
    float phase;
    bool walking;
    bool heel_strike;
    float angle_rad;
    float velocity_rad_s;
    float load_n;
    float torque_ff_nm;    /* pattern torque requested */
    float torque_pd_nm;    /* PD torque requested */
    float torque_cmd_nm;   /* total torque the controller commands */
    float torque_drive_nm; /* the drive's own torque estimate (joint side) */
    float temp_c;
    uint32_t faults;    /* the controller's latched safe_fault mask */
    uint32_t fw_faults; /* fw_fault bits */
    uint16_t driver_age;
} fw_record;

typedef struct {
    uint64_t frames_rx, frames_tx, tx_full, tx_failed;
    uint64_t driver_frames;   /* the drive's (with a fresh state or not: heartbeats, SDO answers) */
    uint64_t loadcell_frames; /* accepted as the load cell's */
    uint64_t error_frames;    /* controller error frames */
    uint64_t error_classes[CAN_EC_COUNT]; /* error frames carrying each class */
    uint64_t bus_budget_faults;           /* comms faults from the error budget */
    uint64_t foreign_frames;              /* neither: another node, or a frame the driver refused */
    uint32_t last_foreign_id;             /* CAN ID of the last foreign frame */
    uint64_t profile_swaps, profile_rejects;
} fw_counters;

typedef struct {
    fw_config cfg;
    motor_driver *drv;
    can_port *can;
    fw_mode mode;
    fw_request req;
    ctl_state ctl;
    prof_profile profiles[2];
    int active;
    bool staged;
    motor_state joint;
    uint32_t last_replies;
    uint16_t driver_age;
    float load_n;
    uint16_t load_age;
    bool comms_fault; /* transport trouble since the controller's last cycle */
    uint16_t tx_full_run;
    uint32_t
        bus_error_level; /* leaky bucket: rate_hz per error, bus_errors_per_s drained a cycle */
    uint32_t calib_seen;
    uint64_t t_calibrate_us; /* when CALIBRATE was entered */
    uint32_t fw_faults;      /* fw_fault bits, latched */
    uint64_t cycle;
    ctl_output out;
    fw_record rec;
    fw_counters n;
} fw_state;

/* The defaults for rate_hz (device_default_config plus the load cell). */
void fw_default_config(fw_config *c, float rate_hz);

/* Before the first tick: refuse a configuration the supervisor cannot keep
 * its promises with on this drive. False, with the reason in err, when the
 * supervisor parameters or the transmission are invalid, or the velocity
 * limit is not strictly inside what the drive's replies can carry at the
 * joint (drv->range.velocity_rad_s / ratio): a limit the drive cannot
 * report could never trigger. */
bool fw_config_check(const fw_config *c, const motor_driver *drv, char *err, size_t n);

/* initial must be a valid profile (prof_validate); if it is not, the
 * controller latches SAFE_F_PROFILE at the first ACTIVE-capable tick. */
void fw_init(fw_state *fw, const fw_config *cfg, motor_driver *drv, can_port *can,
             const prof_profile *initial);

/* One control cycle at monotonic time t_us. */
void fw_tick(fw_state *fw, uint64_t t_us);

/* A request for the next tick (the last one wins). */
void fw_request_mode(fw_state *fw, fw_request r);

/* Validate p and stage it for the next allowed swap. On failure the active
 * and staged profiles are untouched and the reason is returned. */
prof_error fw_stage_profile(fw_state *fw, const prof_profile *p);

/* The profile in use. */
const prof_profile *fw_active_profile(const fw_state *fw);

const char *fw_mode_name(fw_mode m);

#endif
