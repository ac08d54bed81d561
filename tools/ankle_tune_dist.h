/* SPDX-License-Identifier: Apache-2.0 */
/*
 * ankle-tune's ranks: the processes of an `mpirun -np N ankle-tune ...` run
 * (Open MPI), or this one process alone. Started under mpirun (Open MPI puts
 * OMPI_COMM_WORLD_SIZE in the environment) or by a PMIx launcher such as
 * `srun --mpi=pmix` (PMIX_RANK) it calls MPI_Init; started alone it never
 * touches MPI, so a local run needs no MPI runtime.
 * Every rank runs the same program: rank 0 owns the optimiser and the
 * files, broadcasts each population, every rank evaluates its share and the
 * results are merged. No home-made network protocol: only MPI_Bcast and
 * MPI_Allreduce.
 */
#ifndef TOOLS_ANKLE_TUNE_DIST_H
#define TOOLS_ANKLE_TUNE_DIST_H

#include <stddef.h>

typedef struct {
    int rank, size;
    int mpi; /* MPI_Init was called */
} tune_dist;

/* 0, or -1 with the reason on stderr (MPI failed to start). */
int tune_dist_start(int *argc, char ***argv, tune_dist *d);
/* buf (bytes) from rank 0 to every rank. */
int tune_dist_bcast(const tune_dist *d, void *buf, size_t bytes);
/* Every rank's buf, byte for byte ORed, to every rank: each rank fills its
 * own items and leaves the others zero, so the merge is exact. */
int tune_dist_merge(const tune_dist *d, void *buf, size_t bytes);
/* The end of the run on every rank (MPI_Finalize), or of all ranks at once
 * on an error (MPI_Abort with status): a rank that stopped alone would hang
 * the others. */
void tune_dist_stop(const tune_dist *d);
void tune_dist_abort(const tune_dist *d, int status);

#endif
