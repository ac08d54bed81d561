/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CAN-level emulator of an MIT-mode drive (AK series). It decodes the real
 * command frames, closes the drive's own law
 *   tau_m = kp*(p_des - p) + kd*(v_des - v) + t_ff      (driver output side)
 * and simulates the actuator: torque limit (the model's range), thermal
 * derating and an over-temperature fault, a first-order current-loop lag,
 * rotor inertia and friction reflected through the transmission, and the
 * reference driver's watchdog, which zeroes kp, kd and t_ff after
 * timeout_s without a command. It answers every frame addressed to it
 * (special frames included) with a real reply frame.
 * Pure: time comes in, frames come in and go out.
 */
#ifndef SIM_PLANT_MOTOR_EMULATOR_H
#define SIM_PLANT_MOTOR_EMULATOR_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"
#include "hal/motor.h"
#include "hal/motor_mit.h"
#include "sim_plant/drives/actuator.h"

typedef struct {
    mit_ranges ranges;
    uint8_t id;
    uint32_t reply_can_id; /* arbitration ID of replies (the host listens to it) */
    motor_transmission tx; /* the physical transmission to the joint */
    actuator_params act;   /* the actuator; over-temperature is error 1 */
    float timeout_s;       /* watchdog, about 0.025 s */
    float encoder_sign;    /* 1; -1: the encoder counts against the motor's torque
                            * (a polarity fault: the drive's own PD, and every
                            * controller on its readings, becomes positive feedback) */
} mit_emu_params;

typedef struct {
    bool enabled;
    mit_command cmd;
    bool have_cmd;
    uint64_t t_cmd_us;
    actuator_state act;
    uint8_t error; /* 0 or an MIT error code; latched until exit */
    uint8_t forced_error;
    float p_offset_rad;   /* set by the zero command */
    float p_rad, v_rad_s; /* driver-side position and velocity, last step */
    uint32_t commands, specials, timeouts;
} mit_emu_state;

void mit_emu_default_params(mit_emu_params *p, mit_model model, uint8_t id);
void mit_emu_init(mit_emu_state *s, const mit_emu_params *p);

/* A frame seen on the bus. Returns true and fills *reply when it answers (never
 * to an error, extended or remote frame). */
bool mit_emu_receive(mit_emu_state *s, const mit_emu_params *p, const can_frame *in, uint64_t t_us,
                     can_frame *reply);

/* Advance dt_s with the joint at angle_rad / velocity_rad_s (from the plant).
 * Returns the joint torque the actuator applies (N*m, plantarflexion +),
 * friction included. */
float mit_emu_step(mit_emu_state *s, const mit_emu_params *p, float joint_angle_rad,
                   float joint_velocity_rad_s, float dt_s, uint64_t t_us);

/* Rotor inertia seen at the joint (kg*m^2): the plant adds it to the foot. */
float mit_emu_reflected_inertia(const mit_emu_params *p);

#endif
