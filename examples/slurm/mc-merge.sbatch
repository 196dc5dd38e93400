#!/bin/bash
# Merges the shards of mc-array.sbatch into OUT_DIR/samples.csv and
# OUT_DIR/summary.json. Refuses (exit 2, with the reason) when a shard is
# missing, did not finish, or belongs to another spec or seed.
#SBATCH --job-name=ftclab-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:20:00
#SBATCH --output=ftclab-merge-%j.log
set -euo pipefail
out="${1:?usage: sbatch mc-merge.sbatch OUT_DIR}"
ftclab="${FTCLAB:-build/cli/ftclab}"
"$ftclab" merge "$out"/shard-* --out "$out"
