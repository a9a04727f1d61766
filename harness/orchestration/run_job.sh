#!/usr/bin/env bash
# Runs one line of configs/reproduce.jobs, unless it is up to date.
#
# Usage: run_job.sh MPCBENCH RUNSDIR 'JOB LINE'   (from the repository root)
#
# {mpcbench} and {out} in the line become MPCBENCH and RUNSDIR. The job's
# result is its --out file; its stamp (OUT minus .json, plus .stamp) holds the
# command and the sha256 of the binary, of the files the command names (its
# configs), of the models in problems/models/ (the configs' default model, and
# the models' defaults files) and of the trajectory files in configs/trajectories/
# (a --set names them inside a word).
# The job is skipped when the stamp is unchanged and its result (and, for
# `run`, the CSV) exists; otherwise it runs with its output in NAME.log, and
# the stamp is written (atomically) only when it succeeds. A killed job
# leaves no stamp (it is removed before the job starts), so nothing of it
# counts as a result: the next run redoes it.
set -euo pipefail

[[ $# -eq 3 ]] || { echo "usage: run_job.sh MPCBENCH RUNSDIR 'JOB LINE'" >&2; exit 2; }
mpcbench=$1 runs=$2
cmd=${3//\{mpcbench\}/$mpcbench}
cmd=${cmd//\{out\}/$runs}

read -ra words <<< "$cmd"
out="" inputs=("$mpcbench")
for ((i = 1; i < ${#words[@]}; i++)); do
  if [[ ${words[i]} == --out ]]; then
    i=$((i + 1))
    out=${words[i]:-}
  elif [[ -f ${words[i]} ]]; then inputs+=("${words[i]}"); fi
done
[[ $out == *.json ]] || { echo "reproduce: job has no --out FILE.json: $cmd" >&2; exit 2; }
name=$(basename "$out" .json) stamp=${out%.json}.stamp log=${out%.json}.log

expected=$(printf '%s\n' "$cmd"; sha256sum "${inputs[@]}" problems/models/* configs/trajectories/*)
results=("$out")
[[ ${words[1]} == run ]] && results+=("${out%.json}.csv")
if [[ -f $stamp && $(< "$stamp") == "$expected" ]] && ls "${results[@]}" > /dev/null 2>&1; then
  echo "reproduce: $name: up to date, skipped"
  exit 0
fi

rm -f "$stamp"
start=$SECONDS status=0
bash -c "$cmd" > "$log" 2>&1 || status=$?
if ((status)); then
  echo "reproduce: job $name FAILED (exit $status): $cmd" >&2
  tail -n 5 "$log" | sed 's/^/  | /' >&2
  echo "  full log: $log" >&2
  exit "$status"
fi
# Whole or not at all: a job killed while writing its stamp must not leave a
# stamp that a collector (harness/orchestration/sweep.py) could take for a finished job.
printf '%s\n' "$expected" > "$stamp.tmp.$$"
mv "$stamp.tmp.$$" "$stamp"
echo "reproduce: $name: done in $((SECONDS - start)) s"
