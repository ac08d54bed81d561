/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/host/telemetry.h"

#include <math.h>

#include "firmware/host/version.h"

#define DEG_PER_RAD (180.0 / M_PI)

void telemetry_header(FILE *f, const char *source, const char *extra)
{
    fprintf(f, "# ankle-ctl %s, %s\n%s%s\n", ankle_version, source, TELEMETRY_COLUMNS, extra);
}

static void put_faults(FILE *f, uint32_t faults, uint32_t fw_faults)
{
    const char *sep = "";
    for (int i = 0; i < SAFE_NUM_FAULTS; i++)
        if (faults & (1u << i)) {
            fprintf(f, "%s%s", sep, safe_fault_name(1u << i));
            sep = "+";
        }
    for (int i = 0; i < FW_NUM_FAULTS; i++)
        if (fw_faults & (1u << i)) {
            fprintf(f, "%s%s", sep, fw_fault_name(1u << i));
            sep = "+";
        }
}

void telemetry_row(FILE *f, const fw_record *r, uint64_t t0_us)
{
    fprintf(f, "%.6f,%llu,%s,%.2f,%d,%d,%.4f,%.3f,%.2f,%.4f,%.4f,%.4f,%.4f,%.1f,",
            (double)(r->t_us - t0_us) * 1e-6, (unsigned long long)r->cycle, fw_mode_name(r->mode),
            (double)r->phase * 100.0, r->walking, r->heel_strike,
            (double)r->angle_rad * DEG_PER_RAD, (double)r->velocity_rad_s * DEG_PER_RAD,
            (double)r->load_n, (double)r->torque_ff_nm, (double)r->torque_pd_nm,
            (double)r->torque_cmd_nm, (double)r->torque_drive_nm, (double)r->temp_c);
    put_faults(f, r->faults, r->fw_faults);
}
