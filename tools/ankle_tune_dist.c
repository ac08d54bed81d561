/* SPDX-License-Identifier: Apache-2.0 */
/* ankle-tune's ranks over Open MPI (tools/ankle_tune_dist.h). */
#include "tools/ankle_tune_dist.h"

#include <limits.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

int tune_dist_start(int *argc, char ***argv, tune_dist *d)
{
    *d = (tune_dist){.rank = 0, .size = 1, .mpi = 0};
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK"))
        return 0; /* not started by mpirun (or srun --mpi=pmix): one process, no MPI */
    if (MPI_Init(argc, argv) != MPI_SUCCESS) {
        fprintf(stderr, "ankle-tune: MPI_Init failed\n");
        return -1;
    }
    d->mpi = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &d->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &d->size);
    return 0;
}

int tune_dist_bcast(const tune_dist *d, void *buf, size_t bytes)
{
    if (!d->mpi)
        return 0;
    if (bytes > INT_MAX)
        return -1;
    return MPI_Bcast(buf, (int)bytes, MPI_BYTE, 0, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

int tune_dist_merge(const tune_dist *d, void *buf, size_t bytes)
{
    if (!d->mpi)
        return 0;
    if (bytes > INT_MAX)
        return -1;
    return MPI_Allreduce(MPI_IN_PLACE, buf, (int)bytes, MPI_BYTE, MPI_BOR, MPI_COMM_WORLD) ==
                   MPI_SUCCESS
               ? 0
               : -1;
}

void tune_dist_stop(const tune_dist *d)
{
    if (d->mpi)
        MPI_Finalize();
}

void tune_dist_abort(const tune_dist *d, int status)
{
    if (d->mpi && d->size > 1)
        MPI_Abort(MPI_COMM_WORLD, status);
}
