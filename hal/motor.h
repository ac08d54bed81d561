/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Driver-neutral actuator interface. control/ sees only joint quantities
 * (angle and torque positive in plantarflexion); the transmission (ratio,
 * direction, zero offset) is applied here, in motor_send and motor_receive,
 * and nowhere else.
 */
#ifndef HAL_MOTOR_H
#define HAL_MOTOR_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"

typedef struct {
    float torque_nm; /* feed-forward torque */
    bool pd;         /* the driver also closes kp/kd on the targets below */
    float position_rad;
    float velocity_rad_s;
    float kp_nm_per_rad;
    float kd_nm_s_per_rad;
} motor_command;

/* Driver-neutral error bits. */
enum {
    MOTOR_ERR_OVERTEMP = 1u << 0,
    MOTOR_ERR_OVERCURRENT = 1u << 1,
    MOTOR_ERR_OVERVOLTAGE = 1u << 2,
    MOTOR_ERR_UNDERVOLTAGE = 1u << 3,
    MOTOR_ERR_ENCODER = 1u << 4,
    MOTOR_ERR_PHASE = 1u << 5,
    MOTOR_ERR_OTHER = 1u << 6,
    MOTOR_ERR_FAULT_STATE = 1u << 7, /* CiA 402 drive in FAULT */
    MOTOR_ERR_NOT_ENABLED = 1u << 8, /* drive left operation enabled */
    MOTOR_ERR_HEARTBEAT = 1u << 9,   /* the drive's heartbeat stopped */
};

/* Fields of a reply that sat at the end of their encodable range (the raw
 * code saturated, so the true value is at least that far out): MOTOR_SAT_*
 * bits, set afresh from each reply. */
enum {
    MOTOR_SAT_ANGLE = 1u << 0,
    MOTOR_SAT_VELOCITY = 1u << 1,
    MOTOR_SAT_TORQUE = 1u << 2,
};

typedef struct {
    float angle_rad;
    float velocity_rad_s;
    float torque_nm;
    float temp_c;
    uint32_t error;     /* MOTOR_ERR_* bits */
    uint32_t saturated; /* MOTOR_SAT_* bits of the fields of the last reply */
    uint64_t t_us;      /* time of the reply that set this state */
    uint32_t replies;   /* accepted replies so far: a change means fresh data */
} motor_state;

typedef struct {
    float ratio; /* > 0: driver output angle = ratio * joint angle; joint torque = ratio * driver
                    torque */
    float direction; /* +1 or -1: driver output positive = joint plantarflexion (+1) or dorsiflexion
                        (-1) */
    float zero_rad;  /* driver output angle at joint angle 0 */
} motor_transmission;

typedef struct motor_driver motor_driver;

/* What a received frame was to a driver. */
typedef enum {
    MOTOR_RX_NOT_MINE, /* another node's frame, or not a drive frame at all */
    MOTOR_RX_TAKEN,    /* this drive's, no new state: a heartbeat, an SDO answer, a
                          status PDO waiting for its position PDO, a reply that did not
                          decode (the driver counts those) */
    MOTOR_RX_STATE,    /* this drive's, and d->state is fresh */
} motor_rx;

typedef struct {
    /* One step of bringing the drive to torque mode: frames to send (<= max), *ready once done. */
    int (*start)(motor_driver *d, uint64_t t_us, can_frame *out, int max, bool *ready);
    /* Frames for one cycle's command, in driver units. <0: command refused (not finite). */
    int (*command)(motor_driver *d, const motor_command *cmd, uint64_t t_us, can_frame *out,
                   int max);
    /* Frames that leave the drive in its own safe state (exit motor mode, disable). */
    int (*stop)(motor_driver *d, uint64_t t_us, can_frame *out, int max);
    /* A received frame: whose it was, and whether d->state (driver units) is fresh. */
    motor_rx (*receive)(motor_driver *d, const can_frame *f);
} motor_driver_ops;

/* The largest magnitudes a reply can carry without its code saturating. */
typedef struct {
    float angle_rad;
    float velocity_rad_s;
    float torque_nm;
} motor_range;

struct motor_driver {
    const motor_driver_ops *ops;
    motor_transmission tx;
    motor_state state; /* last decoded state, driver units */
    motor_range range; /* of the replies, at the drive output (set by the driver's init) */
};

bool motor_transmission_valid(const motor_transmission *t);

/* d->range seen at the joint through d->tx: velocity / ratio, torque *
 * ratio, angle (range - |zero|) / ratio (at the present zero; 0 if none). */
void motor_joint_range(const motor_driver *d, motor_range *joint);

/* Joint-side command to driver-side frames (transmission applied). */
int motor_send(motor_driver *d, const motor_command *joint, uint64_t t_us, can_frame *out, int max);

/* Offer a frame; on MOTOR_RX_STATE, *joint holds the joint-side state
 * (transmission applied), otherwise it is untouched. Error, extended and
 * remote frames are never a drive's: MOTOR_RX_NOT_MINE, nothing counted. */
motor_rx motor_offer(motor_driver *d, const can_frame *f, motor_state *joint);

/* motor_offer(...) == MOTOR_RX_STATE. */
bool motor_receive(motor_driver *d, const can_frame *f, motor_state *joint);

/* The conversions themselves, exposed for tests and the emulator. */
void motor_cmd_to_driver(const motor_transmission *t, const motor_command *joint,
                         motor_command *drv);
void motor_state_to_joint(const motor_transmission *t, const motor_state *drv, motor_state *joint);

#endif
