#!/bin/bash
# One campaign across 4 nodes with MPI: 4 ranks, one per node, each with all
# of its node's cores as OpenMP threads. Rank 0 writes DIR/samples.csv and
# DIR/summary.json, the same files as a one-process run of the spec.
#
#   sbatch examples/slurm/mc-mpi.sbatch examples/mc/paper-robustness.json results/paper-robustness
#
#SBATCH --job-name=ftclab-mc
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=ftclab-mc-%j.log
set -euo pipefail
spec="${1:?usage: sbatch mc-mpi.sbatch SPEC.json OUT_DIR}"
out="${2:?usage: sbatch mc-mpi.sbatch SPEC.json OUT_DIR}"
ftclab="${FTCLAB:-build/cli/ftclab}"

export OMP_NUM_THREADS="$SLURM_CPUS_PER_TASK"
export OMP_PROC_BIND=close OMP_PLACES=cores
# mpirun reads the allocation from Slurm; `srun --mpi=pmix "$ftclab" ...`
# works as well where Slurm was built with PMIx.
mpirun --bind-to none "$ftclab" mc "$spec" --out "$out"
