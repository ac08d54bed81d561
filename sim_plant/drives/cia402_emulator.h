/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CAN-level emulator of a CiA 402 drive in cyclic synchronous torque mode,
 * with the PDO mapping hal/motor_cia402.h documents. NMT start makes it
 * operational; an expedited SDO write of 0x6060 sets the mode (answered);
 * RPDO1 carries the controlword (the state machine of CiA 402) and the
 * target torque in per mille of rated torque; on SYNC it answers TPDO1
 * (statusword, torque actual) and TPDO2 (position, velocity). It produces
 * its heartbeat and consumes the host's: a lost host heartbeat raises EMCY
 * 0x8130 and the drive goes to FAULT (abort connection option 1), as does
 * over-temperature (EMCY 0x4310). The actuator is sim_plant/actuator.
 */
#ifndef SIM_PLANT_CIA402_EMULATOR_H
#define SIM_PLANT_CIA402_EMULATOR_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can.h"
#include "hal/motor.h"
#include "hal/motor_cia402.h"
#include "sim_plant/drives/actuator.h"

typedef struct {
    cia402_config cfg;     /* node, rated torque, units (as the host uses) */
    motor_transmission tx; /* the physical transmission to the joint */
    actuator_params act;
    uint32_t heartbeat_period_us;       /* its own heartbeat */
    uint32_t host_heartbeat_timeout_us; /* 0x1016 */
    float encoder_sign;                 /* 1; -1: the encoder counts against the torque */
} cia402_emu_params;

typedef struct {
    cia402_state state;
    bool operational;
    uint8_t mode;
    uint16_t last_cw;
    int16_t target_pm;
    bool host_hb_seen;
    uint64_t t_host_hb_us, t_hb_tx_us;
    actuator_state act;
    float p_rad, v_rad_s;
    uint16_t forced_emcy; /* inject: raise this EMCY and fault (0: none) */
    float p_spike_rad;    /* inject: added to the next TPDO2 only */
    uint32_t syncs, emcys;
} cia402_emu_state;

void cia402_emu_default_params(cia402_emu_params *p, uint8_t node);
void cia402_emu_init(cia402_emu_state *s, const cia402_emu_params *p);

/* A frame from the bus: returns the number of answer frames written to out
 * (none for an error, extended or remote frame). */
int cia402_emu_receive(cia402_emu_state *s, const cia402_emu_params *p, const can_frame *in,
                       uint64_t t_us, can_frame *out, int max);

/* Time passes: heartbeat production, host-heartbeat supervision, injected
 * faults. Returns the frames to send. */
int cia402_emu_poll(cia402_emu_state *s, const cia402_emu_params *p, uint64_t t_us, can_frame *out,
                    int max);

/* Advance dt_s with the joint state; returns the joint torque. */
float cia402_emu_step(cia402_emu_state *s, const cia402_emu_params *p, float joint_angle_rad,
                      float joint_velocity_rad_s, float dt_s);

float cia402_emu_reflected_inertia(const cia402_emu_params *p);

#endif
