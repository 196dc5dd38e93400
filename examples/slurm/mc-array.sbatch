#!/bin/bash
# One campaign as a Slurm job array without MPI: task i runs shard i of N
# (the samples whose index is i mod N) into OUT_DIR/shard-i. When every task
# has finished, merge the shards (mc-merge.sbatch does it as a dependent job):
#
#   jid=$(sbatch --parsable examples/slurm/mc-array.sbatch SPEC.json OUT_DIR)
#   sbatch --dependency=afterok:$jid examples/slurm/mc-merge.sbatch OUT_DIR
#
# A failed or timed-out task leaves its shard without shard.json; resubmit
# only that index (sbatch --array=5 ...) and merge again.
#SBATCH --job-name=ftclab-shard
#SBATCH --array=0-15
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=ftclab-shard-%A_%a.log
set -euo pipefail
spec="${1:?usage: sbatch mc-array.sbatch SPEC.json OUT_DIR}"
out="${2:?usage: sbatch mc-array.sbatch SPEC.json OUT_DIR}"
ftclab="${FTCLAB:-build/cli/ftclab}"
shards="${SLURM_ARRAY_TASK_COUNT:?run it as a job array}"

export OMP_NUM_THREADS="$SLURM_CPUS_PER_TASK"
"$ftclab" mc "$spec" --quiet --shard "$SLURM_ARRAY_TASK_ID/$shards" --out "$out/shard-$SLURM_ARRAY_TASK_ID"
