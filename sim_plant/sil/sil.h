/* SPDX-License-Identifier: Apache-2.0 */
/*
 * Software in the loop: the firmware core (firmware/fw.c) unchanged, on a
 * lockstep simulated clock, talking over the loopback CAN bus to the MIT or
 * CiA 402 drive emulator, which drives a plant: the neuromuscular walker
 * (patient.h; sub-steps of at most 0.5 ms inside each control cycle) or
 * the gait bench; the plant's load cell answers on the bus too. Fault
 * injection happens here, on the simulation side.
 */
#ifndef SIM_PLANT_SIL_H
#define SIM_PLANT_SIL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "control/profile.h"
#include "sim_plant/walker/patient.h"

#define SIL_MAX_FAULTS 16
#define SIL_MAX_SPEEDS 8

/* Fault arguments (sil_parse_fault refuses anything outside, NaN included):
 *   T       [0, SIL_MAX_TIME_S] s, and before the end of a --duration run
 *   DUR     [SIL_MIN_BUSOFF_S, SIL_MAX_TIME_S] s
 *   P       (0, 1]
 *   CYCLES  a whole number in [1, SIL_MAX_DELAY_CYCLES] */
#define SIL_MAX_TIME_S       36000.0 /* the longest --duration */
#define SIL_MIN_BUSOFF_S     1e-6    /* one tick of the microsecond clock */
#define SIL_MAX_DELAY_CYCLES 50

typedef enum {
    SIL_F_CAN_DROP,        /* can-drop=P */
    SIL_F_CAN_DELAY,       /* can-delay=CYCLES */
    SIL_F_DRIVER_SILENT,   /* driver-silent@T */
    SIL_F_BUSOFF,          /* busoff@T+DUR */
    SIL_F_ANGLE_SPIKE,     /* angle-spike@T */
    SIL_F_ANGLE_NAN,       /* angle-nan@T */
    SIL_F_LOAD_STUCK,      /* load-stuck@T */
    SIL_F_DRIVER_OVERTEMP, /* driver-overtemp@T */
    SIL_F_DRIVER_ERROR,    /* driver-error@T */
    SIL_F_PROFILE_SWAP,    /* profile-swap@T=FILE */
    SIL_F_PROFILE_CORRUPT, /* profile-corrupt@T: the active profile corrupted in memory */
    SIL_F_NUM
} sil_fault_kind;

typedef struct {
    sil_fault_kind kind;
    double t_s;   /* when (0 for can-drop and can-delay: the whole run) */
    double value; /* probability, cycles or duration */
    char file[256];
} sil_fault;

typedef struct {
    const char *plant;                   /* "bench" or "walker" */
    const char *walker_params;           /* the walker's parameter YAML */
    const walker_params_set *walker_set; /* if set, used instead of walker_params (the optimiser) */
    const char *driver; /* "mit" (AK80-9 emulator) or "cia402" (CST drive emulator) */
    const char *profile_path;
    const prof_profile *profile; /* if set, used instead of profile_path (ankle-tune); it must
                                    pass prof_validate against the firmware's torque limit */
    double push_off_scale;       /* the profile's push-off patterns' peaks times this (1: as loaded;
                                    sim_plant/analysis/push_off.h); the result must still validate */
    double sensor_noise;         /* the walker's sensor noise level (patient.h; 0: exact), from a
                                    stream of seed (rng_stream_seed) */
    double init_speed_m_s;       /* the walker's starting speed (patient_params; 0: the model's) */
    int strides;                 /* measured strides after the warm-up; 0: use duration_s */
    double duration_s;
    double rate_hz;
    uint64_t seed;
    double stride_s;                                                  /* the bench's stride time */
    double speed_t_s[SIL_MAX_SPEEDS], speed_stride_s[SIL_MAX_SPEEDS]; /* stride time changes */
    int n_speeds;
    double stop_at_s; /* < 0: never */
    sil_fault faults[SIL_MAX_FAULTS];
    int n_faults;
    const char *out_dir; /* NULL: no files */
    bool progress; /* a progress line on stderr when it is a terminal (firmware/host/progress.h) */
    int warmup_strides;
    /* Processor in the loop (sim_plant/sil/sil_pil.h): the firmware is this
     * STM32F405 image in QEMU, not the host build (NULL: SIL). MIT drive,
     * 1000 Hz; no fault that reaches into the firmware's memory or driver
     * (angle-nan, profile-swap, profile-corrupt). */
    const char *pil_image;
    const char *qemu; /* NULL: qemu-system-arm */
} sil_options;

/* The shipped defaults, relative to the tree (sil_cli finds them beside
 * the program: firmware/host/data_path.h). */
extern const char sil_default_profile[];
extern const char sil_default_walker[];

/* PIL: the image's tick, timed by its SysTick on the emulated core clock
 * (168 MHz). Under QEMU -icount shift=0 one instruction takes 1 ns of
 * emulated time, so SIL_PIL_INSTR_PER_COUNT instructions per count. */
#define SIL_PIL_CORE_HZ         168e6
#define SIL_PIL_INSTR_PER_COUNT (1e9 / SIL_PIL_CORE_HZ)
#define SIL_PIL_HIST_BINS       48
#define SIL_PIL_HIST_INSTR      250 /* instructions per histogram bin; the last is open */
typedef struct {
    bool on;
    uint64_t ticks;
    uint32_t counts_max;
    uint64_t max_tick;         /* the tick (0-based) of counts_max */
    uint32_t counts_max_other; /* the longest of every other tick */
    double counts_sum;
    uint32_t hist[SIL_PIL_HIST_BINS];
    uint32_t link_errors;
    char text[512]; /* what the image said at boot */
} sil_pil_result;

/* Torque taken off the request by one cause, over the run's cycles. */
typedef enum { SIL_CLIP_LEVER, SIL_CLIP_RATE, SIL_CLIP_LIMIT, SIL_CLIP_KINDS } sil_clip_kind;
/* "load_lever", "rate_limit", "torque_limit" (ankle-sil --json's). */
const char *sil_clip_name(sil_clip_kind k);

typedef struct {
    uint64_t cycles; /* cycles in which it took something */
    double max_nm;   /* the most it took in one cycle */
    double sum_nm;   /* over those cycles */
} sil_clip;

typedef struct {
    int strides;           /* measured (plant) strides */
    uint32_t heel_strikes; /* detected by the firmware */
    double stride_time_s;
    double peak_torque_nm; /* mean over strides of the delivered peak */
    double net_work_j_per_stride, positive_work_j_per_stride, negative_work_j_per_stride;
    double torque_tracking_rmse_nm;
    double max_abs_torque_nm;    /* commanded, whole run */
    double max_abs_delivered_nm; /* delivered at the joint, whole run */
    bool nonfinite_torque;       /* any commanded torque not finite */
    uint64_t deadline_misses;    /* ticks whose wall time exceeded the period */
    uint32_t faults;             /* latched at the end or ever: mask of all seen */
    uint32_t fw_faults;          /* firmware faults (fw_fault bits) seen */
    /* Per --fault, in order. When it took effect (< 0: never: the run ended
     * first, or nothing was ever affected): the first tick at or after T; an
     * angle spike when a spiked reply reached the firmware's bus queue (a
     * lost one is spiked again on the next); can-drop when the first frame
     * was dropped; can-delay from the first tick. A fault that did not take
     * effect has no verdict: it was neither tolerated nor handled. */
    double fault_applied_s[SIL_MAX_FAULTS];
    double time_to_safe_ms[SIL_MAX_FAULTS]; /* from taking effect; < 0: never safe */
    /* The firmware was already in its safe state (damping: before ACTIVE, or
     * an earlier fault) when the fault took effect: no verdict either. */
    bool already_safe[SIL_MAX_FAULTS];
    double realtime_factor;
    double sim_s, wall_s;
    uint64_t glitches, profile_swaps, profile_rejects, frames_dropped;
    /* The controller's clipping (ctl_output's clip_*_nm), host firmware
     * only: the PIL image does not report it. */
    sil_clip clip[SIL_CLIP_KINDS];
    uint64_t ticks;          /* controller cycles run */
    double walking_fraction; /* of measured time */
    double profile_peak_nm;  /* the profile's peak (patterns + PD) on the able-bodied path */
    char final_mode[16];
    sil_pil_result pil; /* pil.on: the firmware ran on the emulated STM32F405 */
    bool walker;        /* the walker plant ran: */
    patient_result pt;  /* its measures */
} sil_result;

void sil_default_options(sil_options *o);

/* Parse one --fault SPEC into o; false with a message in err naming the
 * argument and its allowed range. At most one can-drop and one can-delay. */
bool sil_parse_fault(sil_options *o, const char *spec, char *err, size_t n);

/* The faults of o against the run's length: with a --duration run (strides
 * 0), every T must come before its end. false with a message in err. */
bool sil_check_faults(const sil_options *o, char *err, size_t n);

/* Run; 0 on success, -1 with a message (bad profile, a fault the run
 * cannot reach (sil_check_faults), cannot write output). */
int sil_run(const sil_options *o, sil_result *r, char *err, size_t n);

const char *sil_fault_name(sil_fault_kind k);

#endif
