/* SPDX-License-Identifier: Apache-2.0 */
/*
 * The device configuration: what changes from one ankle, drive or
 * participant to the next, read at start-up from a YAML file instead of being
 * compiled in (schema in firmware/linux/device.yaml, the default file, which
 * holds exactly device_config_default). The loader is the profiles' strict
 * one (firmware/host/strict_yaml.h): unknown, duplicate or missing keys,
 * wrong types, values out of range, and a missing or wrong checksum line are
 * errors at FILE:LINE:COL, and nothing is loaded.
 *
 * Participant: the gait thresholds scale with body mass unless the file
 * gives them (DEVICE_LOAD_ON_N and DEVICE_LOAD_OFF_N at DEVICE_REF_MASS_KG,
 * 0.21 and 0.11 of body weight).
 */
#ifndef FIRMWARE_HOST_DEVICE_CONFIG_H
#define FIRMWARE_HOST_DEVICE_CONFIG_H

#include <stdint.h>
#include <stdio.h>

#include "firmware/fw.h"
#include "firmware/host/strict_yaml.h"
#include "hal/motor_cia402.h"
#include "hal/motor_mit.h"

#define DEVICE_CONFIG_FORMAT    1
#define DEVICE_CONFIG_MAX_BYTES (32 * 1024)
#define DEVICE_NAME_LEN         32 /* including the terminating 0 */
#define DEVICE_REF_MASS_KG      72.2
#define DEVICE_LOAD_ON_N        150.0
#define DEVICE_LOAD_OFF_N       80.0
#define DEVICE_MASS_MIN_KG      20.0
#define DEVICE_MASS_MAX_KG      250.0

typedef enum { DEVICE_DRIVE_MIT, DEVICE_DRIVE_CIA402 } device_drive;

typedef struct {
    char name[DEVICE_NAME_LEN];
    device_drive drive;
    mit_model mit_model;   /* MIT */
    mit_ranges mit_ranges; /* MIT: the model's, as configured */
    uint32_t drive_id;     /* MIT motor ID (1..2047), or the CiA 402 node (1..127) */
    uint32_t reply_id;     /* MIT: the arbitration ID of its replies */
    cia402_config cia402;  /* CiA 402 (node = drive_id) */
    motor_transmission tx;
    float body_mass_kg;
    fw_config fw; /* rate, gait, supervisor, load cell, calibration */
} device_config;

/* Today's compiled-in device (firmware/device.c) on an AK80-9 behind 8:1. */
void device_config_default(device_config *c);

/* 0 and *out filled, or -1 with *err (*out untouched). */
int device_config_load_file(const char *path, device_config *out, sy_error *err);
int device_config_load_buffer(const char *name, const char *buf, size_t len, device_config *out,
                              sy_error *err);

/* The same, accepting a missing or stale checksum line (for `ankle-fw config
 * sign` only); *crc gets its status. */
int device_config_load_unsigned(const char *path, device_config *out, sy_error *err, sy_crc *crc);

/* Write c in canonical form with the checksum line; `header` is NULL or
 * comment lines. Loading the result gives the same configuration. 0, or -1
 * on a write error (the caller checks fflush and fclose). */
int device_config_write(FILE *f, const char *header, const device_config *c);

#endif
