#!/bin/bash
# A robust tuning campaign under Slurm (docs/scaling.md): one MPI rank per node, each
# running as many simulations at once as the cores Slurm gives it. Rank 0 runs the
# search and writes the run directory, so --out must be on a filesystem rank 0's node
# writes to; every rank reads the config (and on --resume the run directory) itself, so
# the repository must be at the same path on every node (a shared filesystem), or the
# ranks are refused at start. Submit from the repository root:
#   sbatch docs/tstune-campaign.sbatch configs/ur5-robust.json
# Requeued or resubmitted with the same --out, the run resumes where it stopped and ends
# with the same result as an uninterrupted one.
#SBATCH --job-name=tstune
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=tstune-%j.log
set -euo pipefail

config=${1:?usage: sbatch docs/tstune-campaign.sbatch CONFIG [RUN_DIR]}
out=${2:-tuning_runs/$(basename "$config" .json)-campaign}

# Threads per rank as Slurm counts them (hardware_concurrency would see the whole node).
threads=${SLURM_CPUS_PER_TASK:-1}
if [ -f "$out/history.jsonl" ]; then
  srun --mpi=pmix build/tstune tune --resume "$out" --threads "$threads"
else
  srun --mpi=pmix build/tstune tune "$config" --out "$out" --threads "$threads"
fi
