/* SPDX-License-Identifier: Apache-2.0 */
/*
 * CMA-ES, the (mu/mu_w, lambda) evolution strategy with covariance matrix
 * adaptation (Hansen's tutorial, arXiv:1604.00772, default parameters),
 * minimising. Ask for a population, evaluate it however you like (e.g. in
 * parallel processes), tell the costs. Deterministic for a seed; the whole
 * state can be saved and loaded to resume a run exactly.
 */
#ifndef TOOLS_CMAES_H
#define TOOLS_CMAES_H

#include <stdint.h>
#include <stdio.h>

typedef struct cmaes cmaes;

#define CMAES_MAX_DIM    2000
#define CMAES_MAX_LAMBDA 10000

/* 1..CMAES_MAX_DIM parameters, start x0 (n), initial step sigma0 > 0,
 * lambda in 2..CMAES_MAX_LAMBDA (0: the default 4 + floor(3 ln n)). NULL on
 * bad arguments or no memory. */
cmaes *cmaes_new(int n, const double *x0, double sigma0, int lambda, uint64_t seed);
void cmaes_free(cmaes *c);

int cmaes_lambda(const cmaes *c);
int cmaes_dim(const cmaes *c);

/* Sample the next population into pop (lambda rows of n). */
void cmaes_ask(cmaes *c, double *pop);

/* The costs of the population from the last ask (lambda values, lower is
 * better; NaN counts as worst). Updates the distribution. */
void cmaes_tell(cmaes *c, const double *cost);

int cmaes_generation(const cmaes *c);
double cmaes_sigma(const cmaes *c);
const double *cmaes_mean(const cmaes *c);

/* The best point seen so far and its cost. */
const double *cmaes_best(const cmaes *c, double *cost);

/* Save the whole state (text, exact: doubles as hex floats); load it back.
 * A loaded state is input: sizes out of the ranges above, generation
 * counters out of order, and non-finite or non-positive numbers where the
 * algorithm needs them (sigma, axis lengths, the mean, C, B) give NULL. */
int cmaes_save(const cmaes *c, FILE *f);
cmaes *cmaes_load(FILE *f);

#endif
