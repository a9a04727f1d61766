#!/usr/bin/env bash
# make reproduce: the paper's experiments, figures and a report from one command.
#
# Usage: harness/orchestration/reproduce.sh MPCBENCH OUTDIR
#
# Runs the jobs of configs/reproduce.jobs (its sweep lines expanded by
# harness/orchestration/jobs.py) in parallel on the local cores (GNU
# parallel), each into OUTDIR/runs/ and skipped when up to date (see
# harness/orchestration/run_job.sh); draws the figures into OUTDIR/figures/ (PNG and PDF);
# renders videos of the disturbance runs (AGD | DDP) and of the AGD circle into
# OUTDIR/videos/ and the frames at the pushes into OUTDIR/figures/push_frames.png
# (mpcbench render, ffmpeg); writes OUTDIR/REPORT.md (plots/report.py) and
# prints the new run's headline metrics against the committed reference copy,
# results/reference/.
# A failed job stops the run (exit 1) and is named with the tail of its log.
# REPRODUCE_JOBS=FILE runs another job file (e.g. a subset) instead;
# REPRODUCE_JOBS_ONLY=1 stops after the jobs (no figures, videos or report:
# for a subset, or to draw them elsewhere from the runs).
#
# To refresh the reference after a full successful run (metrics, solve studies
# gzipped, the report, the PNGs, the videos, the robustness and frontier
# tables; no CSV, no PDF):
#   rm -rf results/reference && mkdir -p results/reference/runs results/reference/figures
#   cp results/latest/REPORT.md results/reference/
#   cp results/latest/figures/*.png results/reference/figures/
#   for f in results/latest/runs/*.json; do [[ $f == */solve-* ]] || cp "$f" results/reference/runs/; done
#   cp results/latest/microbench.json results/reference/   # when `make bench` made one
#   cp -r results/latest/videos results/reference/
#   for d in results/latest/robustness/*/; do   # when `make robustness` made them
#     mkdir -p results/reference/robustness/$(basename "$d")
#     cp "$d"sweep.{csv,json} results/reference/robustness/$(basename "$d")/; done
#   for d in rate reference solvers; do   # when `make frontier` made them
#     mkdir -p results/reference/frontier/$d; cp results/latest/frontier/$d/sweep.{csv,json} results/reference/frontier/$d/; done
#   mkdir -p results/reference/frontier/tune; cp results/latest/frontier/tune/tuning.json results/reference/frontier/tune/
#   cp results/latest/frontier/FRONTIER.md results/reference/frontier/
#   for f in results/latest/runs/solve-*.json; do gzip -9 -n -c "$f" > results/reference/runs/$(basename "$f").gz; done
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: harness/orchestration/reproduce.sh MPCBENCH OUTDIR" >&2
  exit 2
fi
[[ -x $1 ]] || { echo "reproduce: $1: no such executable (make build)" >&2; exit 2; }
mpcbench=$(realpath "$1")
outdir=$(realpath -m "$2")
root=$(cd "$(dirname "$0")/../.." && pwd)
python=${PYTHON:-/usr/bin/python3}
jobs_file=${REPRODUCE_JOBS:-configs/reproduce.jobs}
runs=$outdir/runs figs=$outdir/figures
cd "$root"
mkdir -p "$runs" "$figs"

[[ -f $jobs_file ]] || { echo "reproduce: $jobs_file: no such job file" >&2; exit 2; }
# The job lines, the file's `sweep FILE` lines expanded (exit 2 on a bad line).
jobs=$("$python" harness/orchestration jobs "$jobs_file") || exit 2
echo "reproduce: $(wc -l <<< "$jobs") jobs of $jobs_file on $(nproc) cores -> $runs"
start=$SECONDS
if ! echo "$jobs" |
  parallel --will-cite --halt soon,fail=1 -j "$(nproc)" harness/orchestration/run_job.sh "$mpcbench" "$runs" {}; then
  echo "reproduce: a job failed (named above); no figures or report written" >&2
  exit 1
fi
echo "reproduce: jobs finished in $((SECONDS - start)) s"
[[ ${REPRODUCE_JOBS_ONLY:-0} == 1 ]] && exit 0

plot() { "$python" "plots/$1" "${@:2}"; }
plot path_under_pushes.py agd="$runs/disturbance-agd.csv" ddp="$runs/disturbance-ddp.csv" \
  --out "$figs/path_under_pushes"
plot running_cost.py agd="$runs/circle-agd.csv" ddp="$runs/circle-ddp.csv" --out "$figs/running_cost"
plot ee_position.py agd="$runs/circle-agd.csv" ddp="$runs/circle-ddp.csv" \
  ipopt="$runs/circle-ipopt.csv" --out "$figs/ee_position"
plot convergence.py "$runs/solve-n5.json" "$runs/solve-n20.json" --out "$figs/convergence"
plot solver_bars.py "$runs"/circle-*.json --scenario circle --out "$figs/solver_bars"
plot constraints.py "$runs"/circle-torque-limited-*.json --out "$figs/constraints_torque"
plot robots_tasks.py "$runs"/robots-*.json --out "$figs/robots_tasks"
plot constraints_paths.py "$runs"/circle-wall-*.json "$runs"/circle-joint-limit-*.json \
  --out "$figs/constraints_paths"

# Videos (`mpcbench render`, both at once on two cores): the disturbance
# scenario AGD | DDP and the circle; then a strip of the side-by-side frames
# halfway through each push. A video newer than its runs' files is kept, as
# run_job.sh keeps an up-to-date run.
videos=$outdir/videos
mkdir -p "$videos"
start=$SECONDS
render() {  # OUT RUN.json [BESIDE.json]
  local out=$1 run
  for run in "${@:2}"; do
    [[ $out -nt $run && $out -nt ${run%.json}.csv ]] || {
      "$mpcbench" render "$2" ${3:+--beside "$3"} --out "$out" > /dev/null
      return
    }
  done
}
render "$videos/disturbance-agd-ddp.mp4" "$runs/disturbance-agd.json" \
  "$runs/disturbance-ddp.json" & side_by_side=$!
render "$videos/circle-agd.mp4" "$runs/circle-agd.json" & circle=$!
rendered=true
wait "$side_by_side" || rendered=false
wait "$circle" || rendered=false
$rendered || { echo "reproduce: rendering failed (named above); no report written" >&2; exit 1; }
# The pushes' frame numbers at 30 frames per second, as select's expression.
read -r pushes select < <("$python" -c '
import json, sys
pushes = json.load(open(sys.argv[1]))["config"]["disturbance"]["pushes"]
frames = [round(30 * (p["start_s"] + p["duration_s"] / 2)) for p in pushes]
print(len(frames), "+".join(f"eq(n\\,{n})" for n in frames))' "$runs/disturbance-agd.json")
ffmpeg -loglevel error -y -i "$videos/disturbance-agd-ddp.mp4" \
  -vf "select=$select,scale=iw/2:-2,tile=${pushes}x1" -frames:v 1 "$figs/push_frames.png"
echo "reproduce: videos and frames rendered in $((SECONDS - start)) s -> $videos"

plot report.py "$outdir" --reference results/reference
echo "reproduce: report at $outdir/REPORT.md"
