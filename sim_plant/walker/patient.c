/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/walker/patient.h"

#include <math.h>
#include <string.h>

#include "sim_plant/analysis/refdata.h"
#include "sim_plant/rng/rng.h"
#include "sim_plant/walker/metabolics.h"

#define DEG (180.0 / M_PI)
/* A stride that runs long (the next strike is late) holds the phase just
 * below one cycle rather than wrapping to a new one. */
#define PHASE_MAX 0.999

void patient_params_from(patient_params *p, const walker_params_set *w, double dt_ctl_s)
{
    memset(p, 0, sizeof *p);
    walker_model_init(&p->wk, w->muscle_set);
    walker_params_build(w, &p->wk, dt_ctl_s, &p->rx);
    for (int m = 0; m < p->wk.n_muscles; m++)
        p->slow_twitch[m] = metabolics_slow_twitch_fraction(p->wk.muscle[m].name);
    memcpy(p->init_offsets_rad, w->init_offsets_rad, sizeof p->init_offsets_rad);
    p->leg_length_m = 0.883; /* thigh 0.396 + shank 0.43 + ankle to sole 0.057 */
    p->height_m = 1.80;      /* H0918 stands about 1.8 m tall */
    p->a0 = 0.05;
    p->init_speed_m_s = WALKER_INIT_SPEED_M_S;
}

/* About 1 % of each reading's range in walking: ground load 0..1.2 BW,
 * foot position +-0.5 leg lengths, F/Fmax 0..1, l_ce/lopt 0.5..1.3,
 * v_ce/lopt +-5 /s, trunk tilt +-0.3 rad and its rate +-3 rad/s, knee
 * 0..1.2 rad. */
const patient_noise_sd patient_noise_level1 = {.load_bw = 0.012,
                                               .foot_pos_leg = 0.01,
                                               .force_fmax = 0.01,
                                               .length_lopt = 0.008,
                                               .velocity_lopt_s = 0.1,
                                               .tilt_rad = 0.006,
                                               .tilt_rate_rad_s = 0.06,
                                               .knee_rad = 0.012};

static double noise(patient_state *s, double level, double sd)
{
    return level * sd * rng_gauss(&s->noise_rng);
}

static void add_noise(patient_state *s, const patient_params *p, reflex_sensors *in)
{
    const double level = p->sensor_noise;
    const patient_noise_sd *sd = &patient_noise_level1;
    for (int leg = 0; leg < 2; leg++) {
        /* a load is a force's magnitude: never below 0 */
        in->load_bw[leg] = fmax(0.0, in->load_bw[leg] + noise(s, level, sd->load_bw));
        in->foot_pos[leg] += noise(s, level, sd->foot_pos_leg);
        in->knee_rad[leg] += noise(s, level, sd->knee_rad);
    }
    for (int m = 0; m < p->wk.n_muscles; m++) {
        in->force_norm[m] += noise(s, level, sd->force_fmax);
        in->length_norm[m] += noise(s, level, sd->length_lopt);
        in->velocity_norm[m] += noise(s, level, sd->velocity_lopt_s);
    }
    in->tilt_rad += noise(s, level, sd->tilt_rad);
    in->tilt_rate_rad_s += noise(s, level, sd->tilt_rate_rad_s);
}

static void sensors(const patient_state *s, const patient_params *p, reflex_sensors *in)
{
    memset(in, 0, sizeof *in);
    mbody_kin k;
    mbody_kinematics(&p->wk.mb, s->w.q, s->w.qd, &k);
    const double bw = p->wk.body_mass_kg * p->wk.mb.gravity;
    /* the pelvis COM is 0.0661 m above the hip along the pelvis axis */
    const double pelvis_x = s->w.q[WALKER_X] - sin(s->w.q[WALKER_TILT]) * 0.0661;
    for (int leg = 0; leg < 2; leg++) {
        in->load_bw[leg] = hypot(s->w.grf[leg][0], s->w.grf[leg][1]) / bw;
        in->foot_pos[leg] = (k.cx[WALKER_B_FOOT_R + 3 * leg] - pelvis_x) / p->leg_length_m;
        in->knee_rad[leg] = s->w.q[WALKER_KNEE_R + 3 * leg];
        double since, T;
        in->phase[leg] = patient_stride_timing(s, leg, &since, &T) && T > 0.0
                             ? fmin(since / T, PHASE_MAX)
                             : -1.0;
    }
    for (int m = 0; m < p->wk.n_muscles; m++) {
        const muscle_params *mp = &p->wk.muscle[m].mp;
        in->force_norm[m] = s->w.muscle_force[m] / mp->fmax_n;
        in->length_norm[m] = s->w.ms[m].l_ce_m / mp->lopt_m;
        in->velocity_norm[m] = s->w.ce_velocity_m_s[m] / mp->lopt_m;
    }
    in->tilt_rad = s->w.q[WALKER_TILT];
    in->tilt_rate_rad_s = s->w.qd[WALKER_TILT];
}

/* The same gait, every velocity times k (faster or slower): the stance foot stays planted. */
static void scale_start_velocity(walker_state *w, double k)
{
    for (int j = 0; j < WALKER_DOF; j++)
        w->qd[j] *= k;
}

void patient_sense(patient_state *s, const patient_params *p, reflex_sensors *in)
{
    sensors(s, p, in);
    if (p->sensor_noise > 0.0)
        add_noise(s, p, in);
}

void patient_init(patient_state *s, const patient_params *p)
{
    memset(s, 0, sizeof *s);
    walker_init(&s->w, &p->wk, p->init_offsets_rad, p->a0);
    scale_start_velocity(&s->w, p->init_speed_m_s / WALKER_INIT_SPEED_M_S);
    s->x_start_m = s->w.q[WALKER_X];
    s->noise_rng = rng_seed(p->noise_seed);
    reflex_sensors in;
    sensors(s, p, &in);
    /* H0914's initial state: the right leg in stance, the left in swing */
    reflex_init(&s->rx, &p->rx, REFLEX_EARLY_STANCE, REFLEX_SWING, &in);
    s->last_state[0] = REFLEX_EARLY_STANCE;
    s->last_state[1] = REFLEX_SWING;
    for (int m = 0; m < p->wk.n_muscles; m++)
        s->u[m] = p->a0;
}

int patient_gait_state(const patient_state *s, int leg)
{
    return s->rx.state[leg];
}

double patient_wbam(const patient_state *s, const patient_params *p)
{
    const mbody_model *m = &p->wk.mb;
    mbody_kin k;
    mbody_kinematics(m, s->w.q, s->w.qd, &k);
    double M = 0, cx = 0, cy = 0, vx = 0, vy = 0;
    for (int b = 0; b < m->n_bodies; b++) {
        const double mb = m->body[b].mass_kg;
        M += mb;
        cx += mb * k.cx[b], cy += mb * k.cy[b], vx += mb * k.vx[b], vy += mb * k.vy[b];
    }
    cx /= M, cy /= M, vx /= M, vy /= M;
    double L = 0;
    for (int b = 0; b < m->n_bodies; b++) {
        const double mb = m->body[b].mass_kg;
        L += m->body[b].inertia_kgm2 * k.omega[b] +
             mb * ((k.cx[b] - cx) * (k.vy[b] - vy) - (k.cy[b] - cy) * (k.vx[b] - vx));
    }
    return L;
}

void patient_control(patient_state *s, const patient_params *p)
{
    reflex_sensors in;
    patient_sense(s, p, &in);
    reflex_step(&s->rx, &p->rx, &in, s->u);
}

bool patient_stride_timing(const patient_state *s, int leg, double *since_s, double *prev_stride_s)
{
    const int n = s->strikes[leg];
    if (n < 2)
        return false;
    const double t0 = s->strike_t[leg][(n - 1) % PATIENT_MAX_STEPS];
    *since_s = s->w.t_s - t0;
    *prev_stride_s = t0 - s->strike_t[leg][(n - 2) % PATIENT_MAX_STEPS];
    return true;
}

static void bin_cycle(patient_state *s, const patient_params *p, int leg)
{
    double since, T;
    if (!s->measuring || !patient_stride_timing(s, leg, &since, &T) || !(T > 0.3))
        return;
    const double ph = since / T;
    if (ph >= 1.0)
        return;
    const int b = (int)(ph * PATIENT_BINS);
    const double bw = p->wk.body_mass_kg * p->wk.mb.gravity;
    const int o = WALKER_HIP_R + 3 * leg;
    const double v[6] = {s->w.q[o] * DEG,       -s->w.q[o + 1] * DEG,  s->w.q[o + 2] * DEG,
                         s->w.grf[leg][1] / bw, s->w.grf[leg][0] / bw, s->w.knee_load_n[leg] / bw};
    patient_cycle_bins *cb = &s->bins[leg];
    for (int i = 0; i < 6; i++)
        cb->sum[i][b] += v[i];
    for (int m = 0; m < p->wk.n_muscles; m++)
        cb->u_sum[m][b] += s->u[m];
    cb->count[b]++;
}

void patient_substep(patient_state *s, const patient_params *p, double tau_pf, double h)
{
    if (s->w.fell)
        return;
    walker_step(&s->w, &p->wk, s->u, tau_pf, h);
    if (s->w.fell)
        return;
    const double bw = p->wk.body_mass_kg * p->wk.mb.gravity;
    for (int leg = 0; leg < 2; leg++) {
        const int st = s->rx.state[leg];
        if (st == REFLEX_EARLY_STANCE && s->last_state[leg] == REFLEX_LANDING) {
            /* heel strike: close the stride's knee-load peak and WBAM ranges */
            const int n = s->strikes[leg];
            mbody_kin k;
            mbody_kinematics(&p->wk.mb, s->w.q, s->w.qd, &k);
            s->strike_t[leg][n % PATIENT_MAX_STEPS] = s->w.t_s;
            s->strike_x[leg][n % PATIENT_MAX_STEPS] = k.cx[WALKER_B_FOOT_R + 3 * leg];
            s->strikes[leg]++;
            if (s->measuring && n >= 1) {
                s->knee_peak_sum[leg] += s->knee_peak_cycle[leg];
                s->knee_peak_n[leg]++;
                /* a stride counts for the angular momentum when both halves were sampled */
                if (leg == 0 && s->wbam_hi[0] >= s->wbam_lo[0] && s->wbam_hi[1] >= s->wbam_lo[1]) {
                    for (int half = 0; half < 2; half++)
                        s->wbam_sum[half] += s->wbam_hi[half] - s->wbam_lo[half];
                    s->wbam_n++;
                }
            }
            s->knee_peak_cycle[leg] = 0;
            if (leg == 0)
                for (int half = 0; half < 2; half++)
                    s->wbam_lo[half] = INFINITY, s->wbam_hi[half] = -INFINITY;
        }
        s->last_state[leg] = st;
    }
    if (!s->measuring)
        return;
    for (int m = 0; m < p->wk.n_muscles; m++) {
        const muscle_params *mp = &p->wk.muscle[m].mp;
        const double f_ce = s->w.muscle_force[m];
        const double a = s->w.ms[m].a, l_ce = s->w.ms[m].l_ce_m, v_ce = s->w.ce_velocity_m_s[m];
        s->energy_j += h * metabolics_wang2012_w(mp, s->u[m], a, l_ce, v_ce, f_ce);
        s->energy_uchida2016_net_j +=
            h * metabolics_uchida2016_w(mp, s->u[m], a, l_ce, v_ce,
                                        metabolics_active_force_n(mp, a, l_ce, v_ce),
                                        p->slow_twitch[m]);
    }
    s->energy_j += h * PATIENT_BASAL_W_KG * p->wk.body_mass_kg;
    for (int leg = 0; leg < 2; leg++) {
        s->knee_peak_cycle[leg] = fmax(s->knee_peak_cycle[leg], s->w.knee_load_n[leg] / bw);
        bin_cycle(s, p, leg);
    }
}

void patient_sample(patient_state *s, const patient_params *p)
{
    if (!s->measuring || s->w.fell)
        return;
    s->tilt_abs_sum_rad += fabs(s->w.q[WALKER_TILT]);
    s->tilt_n++;
    double since, T;
    if (patient_stride_timing(s, 0, &since, &T)) {
        const int half = since < 0.5 * T ? 0 : 1;
        const double L = patient_wbam(s, p);
        s->wbam_lo[half] = fmin(s->wbam_lo[half], L);
        s->wbam_hi[half] = fmax(s->wbam_hi[half], L);
    }
}

void patient_measure_from(patient_state *s)
{
    s->measuring = true;
    s->t_from_s = s->w.t_s;
    s->x_from_m = s->w.q[WALKER_X];
    s->energy_j = 0;
    s->energy_uchida2016_net_j = 0;
    for (int leg = 0; leg < 2; leg++) {
        s->knee_peak_cycle[leg] = 0;
        s->knee_peak_sum[leg] = 0;
        s->knee_peak_n[leg] = 0;
    }
    s->wbam_n = 0;
    s->wbam_sum[0] = s->wbam_sum[1] = 0;
    s->tilt_abs_sum_rad = 0;
    s->tilt_n = 0;
    for (int half = 0; half < 2; half++)
        s->wbam_lo[half] = INFINITY, s->wbam_hi[half] = -INFINITY;
    memset(s->bins, 0, sizeof s->bins);
}

static double mean_stride(const patient_state *s, int leg, double t_from, int *n_out)
{
    const int n = s->strikes[leg];
    int first = n > PATIENT_MAX_STEPS ? n - PATIENT_MAX_STEPS : 0;
    while (first < n && s->strike_t[leg][first % PATIENT_MAX_STEPS] < t_from)
        first++;
    *n_out = n - 1 - first;
    if (*n_out < 1)
        return 0;
    return (s->strike_t[leg][(n - 1) % PATIENT_MAX_STEPS] -
            s->strike_t[leg][first % PATIENT_MAX_STEPS]) /
           *n_out;
}

/* The strides' durations' spread, SD over mean, of the strides from t_from
 * on, the mean of both legs' (a leg with fewer than 3 strides has none: 0). */
static double stride_time_cv(const patient_state *s, double t_from)
{
    double cv_sum = 0.0;
    int legs = 0;
    for (int leg = 0; leg < 2; leg++) {
        const int n = s->strikes[leg];
        double mean = 0.0, m2 = 0.0, prev = NAN; /* Welford's running mean and squares */
        int k = 0;
        for (int i = n > PATIENT_MAX_STEPS ? n - PATIENT_MAX_STEPS : 0; i < n; i++) {
            const double t = s->strike_t[leg][i % PATIENT_MAX_STEPS];
            if (t >= t_from && isfinite(prev)) {
                const double d = t - prev, delta = d - mean;
                mean += delta / ++k;
                m2 += delta * (d - mean);
            }
            prev = t >= t_from ? t : NAN;
        }
        if (k >= 3 && mean > 0.0) {
            cv_sum += sqrt(m2 / (k - 1)) / mean;
            legs++;
        }
    }
    return legs ? cv_sum / legs : 0.0;
}

/* The floor under the data's SD in Eq. 1: ground forces have no spread in
 * swing, where a division by the bare SD would weigh one early heel strike
 * above the whole cycle. Angles' SDs are all above it (2.2 deg at least). */
#define TRACKING_SD_FLOOR_DEG 2.0
#define TRACKING_SD_FLOOR_BW  0.05

const char *const patient_tracked_name[PATIENT_TRACKED] = {"hip_deg", "knee_deg", "ankle_deg",
                                                           "vgrf_bw", "apgrf_bw"};

void patient_tracking_of(const patient_cycle_bins bins[2], patient_tracking *t)
{
    static const size_t mean[PATIENT_TRACKED] = {
        REF_FIELD(hip_angle_deg), REF_FIELD(knee_angle_deg), REF_FIELD(ankle_angle_deg),
        REF_FIELD(vgrf_bw), REF_FIELD(apgrf_bw)};
    static const size_t sd[PATIENT_TRACKED] = {REF_FIELD(hip_angle_sd), REF_FIELD(knee_angle_sd),
                                               REF_FIELD(ankle_angle_sd), REF_FIELD(vgrf_sd),
                                               REF_FIELD(apgrf_sd)};
    static const double offset[PATIENT_TRACKED] = {0, 0, REF_ANKLE_OFFSET_DEG, 0, 0};
    static const double floor_sd[PATIENT_TRACKED] = {TRACKING_SD_FLOOR_DEG, TRACKING_SD_FLOOR_DEG,
                                                     TRACKING_SD_FLOOR_DEG, TRACKING_SD_FLOOR_BW,
                                                     TRACKING_SD_FLOOR_BW};
    double se_k = 0, se_g = 0, z2 = 0;
    int n_k = 0, n_g = 0;
    for (int leg = 0; leg < 2; leg++) {
        double se[PATIENT_TRACKED] = {0};
        int n_leg = 0;
        for (int b = 0; b < PATIENT_BINS; b++) {
            if (!bins[leg].count[b])
                continue;
            const double ph = (b + 0.5) / PATIENT_BINS;
            n_leg++;
            for (int i = 0; i < PATIENT_TRACKED; i++) {
                const double e =
                    bins[leg].sum[i][b] / bins[leg].count[b] - ref_interp(mean[i], ph) - offset[i];
                const double z = e / fmax(ref_interp(sd[i], ph), floor_sd[i]);
                z2 += z * z;
                se[i] += e * e;
                if (i < 3)
                    se_k += e * e, n_k++;
                else
                    se_g += e * e, n_g++;
            }
        }
        for (int i = 0; i < PATIENT_TRACKED; i++)
            t->channel_rmse[leg][i] = n_leg ? sqrt(se[i] / n_leg) : NAN;
    }
    const int n = n_k + n_g;
    t->kinematics_rmse_deg = n_k ? sqrt(se_k / n_k) : 0;
    t->grf_rmse_bw = n_g ? sqrt(se_g / n_g) : 0;
    t->sd_normalised_error = n ? z2 / n : 0;
    t->samples = n;
}

void patient_finish(const patient_state *s, const patient_params *p, patient_result *r)
{
    memset(r, 0, sizeof *r);
    r->metabolic_model = "Wang2012";
    r->fell = s->w.fell;
    r->t_fell_s = s->w.fell ? s->w.t_fell_s : -1;
    r->sim_s = s->w.t_s;
    r->distance_m = s->w.q[WALKER_X] - s->x_start_m;
    const double T = s->w.t_s - s->t_from_s;
    const double dist = s->w.q[WALKER_X] - s->x_from_m;
    r->walking_speed_m_s = T > 0 ? dist / T : 0;
    r->metabolic_cost_j_per_kg_m = dist > 0.1 ? s->energy_j / (p->wk.body_mass_kg * dist) : 0;
    r->metabolic_cost_net_j_per_kg_m =
        dist > 0.1 ? r->metabolic_cost_j_per_kg_m - PATIENT_BASAL_W_KG * T / dist : 0;
    if (dist > 0.1) { /* (0 otherwise, as Wang's) */
        r->metabolic_cost_uchida2016_net_j_per_kg_m =
            s->energy_uchida2016_net_j / (p->wk.body_mass_kg * dist);
        r->metabolic_cost_uchida2016_j_per_kg_m = r->metabolic_cost_uchida2016_net_j_per_kg_m +
                                                  METABOLICS_UCHIDA2016_BASAL_W_KG * T / dist;
    }
    r->knee_load_peak_bw_residual = s->knee_peak_n[0] ? s->knee_peak_sum[0] / s->knee_peak_n[0] : 0;
    r->knee_load_peak_bw_intact = s->knee_peak_n[1] ? s->knee_peak_sum[1] / s->knee_peak_n[1] : 0;
    const double norm = p->wk.body_mass_kg * p->height_m * fmax(r->walking_speed_m_s, 0.1);
    if (s->wbam_n) {
        r->wbam_range_first_half = s->wbam_sum[0] / s->wbam_n / norm;
        r->wbam_range_second_half = s->wbam_sum[1] / s->wbam_n / norm;
        r->wbam_range_difference = r->wbam_range_first_half - r->wbam_range_second_half;
    }
    r->pelvis_tilt_mean_abs_deg = s->tilt_n ? s->tilt_abs_sum_rad / s->tilt_n * DEG : 0;
    r->stride_time_residual_s = mean_stride(s, 0, s->t_from_s, &r->strides_residual);
    r->stride_time_intact_s = mean_stride(s, 1, s->t_from_s, &r->strides_intact);
    r->stride_time_cv = stride_time_cv(s, s->t_from_s);
    patient_tracking_of(s->bins, &r->tracking);
    r->kinematics_rmse_deg = r->tracking.kinematics_rmse_deg;
    r->grf_rmse_bw = r->tracking.grf_rmse_bw;
    /* step length: the distance the stepping foot lands ahead of the other
     * one (the strike rings hold the last PATIENT_MAX_STEPS strikes per leg) */
    double step_sum[2] = {0}, step_n[2] = {0};
    for (int leg = 0; leg < 2; leg++) {
        const int other = 1 - leg, n = s->strikes[leg], no = s->strikes[other];
        for (int i = n > PATIENT_MAX_STEPS ? n - PATIENT_MAX_STEPS : 0; i < n; i++) {
            const double t = s->strike_t[leg][i % PATIENT_MAX_STEPS];
            if (t < s->t_from_s)
                continue;
            double xo = NAN, to = -INFINITY; /* the other foot's last strike before this one */
            for (int j = no > PATIENT_MAX_STEPS ? no - PATIENT_MAX_STEPS : 0; j < no; j++) {
                const double tj = s->strike_t[other][j % PATIENT_MAX_STEPS];
                if (tj < t && tj > to)
                    to = tj, xo = s->strike_x[other][j % PATIENT_MAX_STEPS];
            }
            if (isfinite(xo)) {
                step_sum[leg] += s->strike_x[leg][i % PATIENT_MAX_STEPS] - xo;
                step_n[leg]++;
            }
        }
    }
    if (step_n[0] && step_n[1]) {
        const double lr = step_sum[0] / step_n[0], li = step_sum[1] / step_n[1];
        r->step_length_asymmetry = (lr - li) / (0.5 * (lr + li));
    }
}
