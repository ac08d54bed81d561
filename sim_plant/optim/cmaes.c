/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/optim/cmaes.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "sim_plant/rng/rng.h"

struct cmaes {
    int n, lambda, mu, gen;
    double sigma, mueff, cc, cs, c1, cmu, damps, chi_n;
    double *w; /* mu weights */
    double *mean, *pc, *ps;
    double *C, *B, *D; /* covariance, its eigenvectors (columns) and sqrt eigenvalues */
    double *pop, *z;   /* last population (lambda x n) and its y = (x - m) / sigma */
    double *best;
    double best_cost;
    uint64_t rng;
    int eigen_gen;
};

static void setup(cmaes *c)
{
    const int n = c->n;
    c->mu = c->lambda / 2;
    double sw = 0, sw2 = 0;
    for (int i = 0; i < c->mu; i++) {
        c->w[i] = log((c->lambda + 1) / 2.0) - log(i + 1.0);
        sw += c->w[i];
    }
    for (int i = 0; i < c->mu; i++) {
        c->w[i] /= sw;
        sw2 += c->w[i] * c->w[i];
    }
    c->mueff = 1.0 / sw2;
    c->cc = (4 + c->mueff / n) / (n + 4 + 2 * c->mueff / n);
    c->cs = (c->mueff + 2) / (n + c->mueff + 5);
    c->c1 = 2 / ((n + 1.3) * (n + 1.3) + c->mueff);
    c->cmu = fmin(1 - c->c1, 2 * (c->mueff - 2 + 1 / c->mueff) / ((n + 2) * (n + 2) + c->mueff));
    c->damps = 1 + 2 * fmax(0, sqrt((c->mueff - 1) / (n + 1)) - 1) + c->cs;
    c->chi_n = sqrt((double)n) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));
}

static cmaes *alloc(int n, int lambda)
{
    cmaes *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->n = n;
    c->lambda = lambda;
    c->w = calloc((size_t)lambda, sizeof(double));
    c->mean = calloc((size_t)n, sizeof(double));
    c->pc = calloc((size_t)n, sizeof(double));
    c->ps = calloc((size_t)n, sizeof(double));
    c->C = calloc((size_t)n * n, sizeof(double));
    c->B = calloc((size_t)n * n, sizeof(double));
    c->D = calloc((size_t)n, sizeof(double));
    c->pop = calloc((size_t)lambda * n, sizeof(double));
    c->z = calloc((size_t)lambda * n, sizeof(double));
    c->best = calloc((size_t)n, sizeof(double));
    if (!c->w || !c->mean || !c->pc || !c->ps || !c->C || !c->B || !c->D || !c->pop || !c->z ||
        !c->best) {
        cmaes_free(c);
        return NULL;
    }
    return c;
}

cmaes *cmaes_new(int n, const double *x0, double sigma0, int lambda, uint64_t seed)
{
    if (n < 1 || n > CMAES_MAX_DIM || !(sigma0 > 0) || !isfinite(sigma0) || lambda == 1 ||
        lambda < 0 || lambda > CMAES_MAX_LAMBDA)
        return NULL;
    if (lambda == 0)
        lambda = 4 + (int)floor(3 * log((double)n));
    cmaes *c = alloc(n, lambda);
    if (!c)
        return NULL;
    setup(c);
    c->sigma = sigma0;
    memcpy(c->mean, x0, (size_t)n * sizeof(double));
    memcpy(c->best, x0, (size_t)n * sizeof(double));
    c->best_cost = INFINITY;
    for (int i = 0; i < n; i++) {
        c->C[i * n + i] = 1;
        c->B[i * n + i] = 1;
        c->D[i] = 1;
    }
    c->rng = rng_seed(seed);
    return c;
}

void cmaes_free(cmaes *c)
{
    if (!c)
        return;
    free(c->w);
    free(c->mean);
    free(c->pc);
    free(c->ps);
    free(c->C);
    free(c->B);
    free(c->D);
    free(c->pop);
    free(c->z);
    free(c->best);
    free(c);
}

int cmaes_lambda(const cmaes *c)
{
    return c->lambda;
}
int cmaes_dim(const cmaes *c)
{
    return c->n;
}
int cmaes_generation(const cmaes *c)
{
    return c->gen;
}
double cmaes_sigma(const cmaes *c)
{
    return c->sigma;
}
const double *cmaes_mean(const cmaes *c)
{
    return c->mean;
}

const double *cmaes_best(const cmaes *c, double *cost)
{
    if (cost)
        *cost = c->best_cost;
    return c->best;
}

/* Eigen-decomposition of C by cyclic Jacobi rotations: C = B diag(D^2) B^T. */
static void eigen(cmaes *c)
{
    const int n = c->n;
    double *a = malloc((size_t)n * n * sizeof(double));
    if (!a)
        return;
    memcpy(a, c->C, (size_t)n * n * sizeof(double));
    for (int i = 0; i < n * n; i++)
        c->B[i] = (i / n == i % n) ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 100; sweep++) {
        double off = 0;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++)
                off += a[p * n + q] * a[p * n + q];
        if (off < 1e-30)
            break;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) {
                const double apq = a[p * n + q];
                if (fabs(apq) < 1e-300)
                    continue;
                const double theta = (a[q * n + q] - a[p * n + p]) / (2 * apq);
                const double t = copysign(1.0, theta) / (fabs(theta) + sqrt(theta * theta + 1));
                const double cs = 1 / sqrt(t * t + 1), sn = t * cs;
                for (int k = 0; k < n; k++) {
                    const double akp = a[k * n + p], akq = a[k * n + q];
                    a[k * n + p] = cs * akp - sn * akq;
                    a[k * n + q] = sn * akp + cs * akq;
                }
                for (int k = 0; k < n; k++) {
                    const double apk = a[p * n + k], aqk = a[q * n + k];
                    a[p * n + k] = cs * apk - sn * aqk;
                    a[q * n + k] = sn * apk + cs * aqk;
                }
                for (int k = 0; k < n; k++) {
                    const double bkp = c->B[k * n + p], bkq = c->B[k * n + q];
                    c->B[k * n + p] = cs * bkp - sn * bkq;
                    c->B[k * n + q] = sn * bkp + cs * bkq;
                }
            }
    }
    for (int i = 0; i < n; i++)
        c->D[i] = sqrt(fmax(a[i * n + i], 1e-300));
    free(a);
}

void cmaes_ask(cmaes *c, double *pop)
{
    const int n = c->n;
    for (int k = 0; k < c->lambda; k++) {
        /* y = B D g with g ~ N(0, I); the population row is the scratch for D g */
        double *y = &c->z[k * n];
        double *g = &c->pop[k * n];
        for (int j = 0; j < n; j++)
            g[j] = rng_gauss(&c->rng) * c->D[j];
        for (int i = 0; i < n; i++) {
            double v = 0;
            for (int j = 0; j < n; j++)
                v += c->B[i * n + j] * g[j];
            y[i] = v;
        }
        for (int i = 0; i < n; i++)
            pop[k * n + i] = c->pop[k * n + i] = c->mean[i] + c->sigma * y[i];
    }
}

typedef struct {
    double cost;
    int idx;
} ranked;

static int cmp_ranked(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    if (x->cost < y->cost)
        return -1;
    if (x->cost > y->cost)
        return 1;
    return x->idx - y->idx; /* stable: reproducible */
}

void cmaes_tell(cmaes *c, const double *cost)
{
    const int n = c->n, lam = c->lambda;
    ranked *r = malloc((size_t)lam * sizeof *r);
    double *ymean = calloc((size_t)n, sizeof(double)), *tmp = calloc((size_t)n, sizeof(double));
    if (!r || !ymean || !tmp) {
        free(r);
        free(ymean);
        free(tmp);
        return;
    }
    for (int k = 0; k < lam; k++) {
        r[k].cost = isnan(cost[k]) ? INFINITY : cost[k];
        r[k].idx = k;
    }
    qsort(r, (size_t)lam, sizeof *r, cmp_ranked);
    if (r[0].cost < c->best_cost) {
        c->best_cost = r[0].cost;
        memcpy(c->best, &c->pop[r[0].idx * n], (size_t)n * sizeof(double));
    }
    for (int i = 0; i < c->mu; i++)
        for (int j = 0; j < n; j++)
            ymean[j] += c->w[i] * c->z[r[i].idx * n + j];
    for (int j = 0; j < n; j++)
        c->mean[j] += c->sigma * ymean[j];

    /* C^(-1/2) ymean = B D^-1 B^T ymean */
    for (int i = 0; i < n; i++) {
        double v = 0;
        for (int j = 0; j < n; j++)
            v += c->B[j * n + i] * ymean[j];
        tmp[i] = v / c->D[i];
    }
    double ps_norm = 0;
    for (int i = 0; i < n; i++) {
        double v = 0;
        for (int j = 0; j < n; j++)
            v += c->B[i * n + j] * tmp[j];
        c->ps[i] = (1 - c->cs) * c->ps[i] + sqrt(c->cs * (2 - c->cs) * c->mueff) * v;
        ps_norm += c->ps[i] * c->ps[i];
    }
    ps_norm = sqrt(ps_norm);
    c->gen++;
    const double hsig_lhs = ps_norm / sqrt(1 - pow(1 - c->cs, 2.0 * c->gen)) / c->chi_n;
    const int hsig = hsig_lhs < 1.4 + 2.0 / (n + 1);
    for (int i = 0; i < n; i++)
        c->pc[i] = (1 - c->cc) * c->pc[i] + hsig * sqrt(c->cc * (2 - c->cc) * c->mueff) * ymean[i];
    const double dh = (1 - hsig) * c->cc * (2 - c->cc);
    for (int i = 0; i < n; i++)
        for (int j = 0; j <= i; j++) {
            double rank_mu = 0;
            for (int k = 0; k < c->mu; k++)
                rank_mu += c->w[k] * c->z[r[k].idx * n + i] * c->z[r[k].idx * n + j];
            const double v = (1 - c->c1 - c->cmu) * c->C[i * n + j] +
                             c->c1 * (c->pc[i] * c->pc[j] + dh * c->C[i * n + j]) +
                             c->cmu * rank_mu;
            c->C[i * n + j] = c->C[j * n + i] = v;
        }
    c->sigma *= exp((c->cs / c->damps) * (ps_norm / c->chi_n - 1));
    /* refresh the eigen-decomposition often enough for O(n^2) amortised cost */
    if (c->gen - c->eigen_gen >= fmax(1.0, lam / (c->c1 + c->cmu) / n / 10)) {
        eigen(c);
        c->eigen_gen = c->gen;
    }
    free(r);
    free(ymean);
    free(tmp);
}

/* ---- save / load ------------------------------------------------------------ */

static void put_vec(FILE *f, const char *name, const double *v, int n)
{
    fprintf(f, "%s", name);
    for (int i = 0; i < n; i++)
        fprintf(f, " %a", v[i]);
    fputc('\n', f);
}

static int get_vec(FILE *f, const char *name, double *v, int n)
{
    char word[32];
    if (fscanf(f, "%31s", word) != 1 || strcmp(word, name) != 0)
        return -1;
    for (int i = 0; i < n; i++)
        if (fscanf(f, "%la", &v[i]) != 1)
            return -1;
    return 0;
}

int cmaes_save(const cmaes *c, FILE *f)
{
    fprintf(f, "cmaes 1 %d %d %d %d %llu\n", c->n, c->lambda, c->gen, c->eigen_gen,
            (unsigned long long)c->rng);
    put_vec(f, "sigma", &c->sigma, 1);
    put_vec(f, "best_cost", &c->best_cost, 1);
    put_vec(f, "mean", c->mean, c->n);
    put_vec(f, "pc", c->pc, c->n);
    put_vec(f, "ps", c->ps, c->n);
    put_vec(f, "C", c->C, c->n * c->n);
    put_vec(f, "B", c->B, c->n * c->n);
    put_vec(f, "D", c->D, c->n);
    put_vec(f, "best", c->best, c->n);
    return ferror(f) ? -1 : 0;
}

static bool all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return false;
    return true;
}

/* What the algorithm relies on in a loaded state. */
static bool state_ok(const cmaes *c)
{
    const int n = c->n;
    if (!(c->sigma > 0) || !isfinite(c->sigma) || isnan(c->best_cost))
        return false;
    for (int i = 0; i < n; i++)
        if (!(c->D[i] > 0) || !isfinite(c->D[i]))
            return false;
    return all_finite(c->mean, n) && all_finite(c->pc, n) && all_finite(c->ps, n) &&
           all_finite(c->C, n * n) && all_finite(c->B, n * n) && all_finite(c->best, n);
}

cmaes *cmaes_load(FILE *f)
{
    int version, n, lambda, gen, eg;
    unsigned long long rng;
    if (fscanf(f, "cmaes %d %d %d %d %d %llu", &version, &n, &lambda, &gen, &eg, &rng) != 6 ||
        version != 1 || n < 1 || n > CMAES_MAX_DIM || lambda < 2 || lambda > CMAES_MAX_LAMBDA ||
        gen < 0 || eg < 0 || eg > gen)
        return NULL;
    cmaes *c = alloc(n, lambda);
    if (!c)
        return NULL;
    setup(c);
    c->gen = gen;
    c->eigen_gen = eg;
    c->rng = rng;
    if (get_vec(f, "sigma", &c->sigma, 1) || get_vec(f, "best_cost", &c->best_cost, 1) ||
        get_vec(f, "mean", c->mean, n) || get_vec(f, "pc", c->pc, n) ||
        get_vec(f, "ps", c->ps, n) || get_vec(f, "C", c->C, n * n) ||
        get_vec(f, "B", c->B, n * n) || get_vec(f, "D", c->D, n) ||
        get_vec(f, "best", c->best, n) || !state_ok(c)) {
        cmaes_free(c);
        return NULL;
    }
    return c;
}
