#!/usr/bin/env bash
# Submits a plan (`revmesh experiment NAME --plan --out DIR > PLAN`: one self-contained
# command a line) as one Slurm job array, task i running line i. Prints the job id
# (sbatch --parsable). Extra arguments go to sbatch (e.g. --partition, --time, --wait).
#   scripts/slurm-plan.sh PLAN [SBATCH OPTIONS...]
# Then, once the array is done: revmesh experiment NAME --collect --out DIR
set -euo pipefail
if [ $# -lt 1 ] || [ ! -f "$1" ]; then
  echo "usage: $0 PLAN [SBATCH OPTIONS...]" >&2
  exit 2
fi
plan=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
shift
n=$(grep -c . "$plan")
[ "$n" -gt 0 ] || { echo "$0: $plan has no commands" >&2; exit 2; }
# Each task runs its line of the plan with bash; the line names its own output directory.
exec sbatch --parsable --array="1-$n" --job-name=revmesh-plan "$@" \
  --wrap "bash -c \"\$(sed -n \"\${SLURM_ARRAY_TASK_ID}p\" '$plan')\""
