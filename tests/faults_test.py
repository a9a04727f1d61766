#!/usr/bin/python3
"""Faults survived: runs killed midway and writes that fail (MPCBENCH names the binary).

- A sweep (harness/orchestration sweep on configs/sweeps/tiny.json, its jobs through
  harness/orchestration/run_job.sh as make reproduce's) and make reproduce's jobs
  (harness/orchestration/reproduce.sh on a job file of three) killed with SIGKILL, every
  process it started, once a first job has finished: every result file left is whole
  (JSON that parses, a CSV whose rows all have the header's columns), and the
  rerun completes, redoes no finished job and counts each run once.
- A write that fails (the file size limit, ulimit -f, with SIGXFSZ ignored as
  a shell's `trap '' XFSZ` does: write() fails with EFBIG, as on a full disk
  with ENOSPC), on the CSV and, in a shorter run, on the metrics file after
  the CSV: mpcbench exits 1 with one line naming the file, and leaves no file.
"""
import csv
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MPCBENCH = os.environ.get("MPCBENCH", os.path.join(ROOT, "build", "mpcbench"))
def whole(path):
    """None when a result file is whole, else what is wrong with it."""
    with open(path, newline="") as f:
        text = f.read()
    if path.endswith(".json"):
        try:
            json.loads(text)
        except ValueError as e:
            return f"not JSON: {e}"
        return None
    if not text.endswith("\n"):
        return "its last row has no line end"
    rows = list(csv.reader(text.splitlines()))
    bad = [i for i, row in enumerate(rows) if len(row) != len(rows[0])]
    return f"rows {bad[:5]} lack columns" if bad else None


def session(sid):
    """The processes of session sid (GNU parallel may give its jobs process groups
    of their own, never a session)."""
    pids = []
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            with open(stat) as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] != "Z" and int(fields[3]) == sid:  # state, ppid, pgrp, session
            pids.append(int(stat.split("/")[2]))
    return pids


def kill_session(sid):
    """SIGKILL to every process of the session, until none is left."""
    while pids := session(sid):
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.01)


def kill_when(command, ready):
    """Starts command in a session of its own and SIGKILLs all of it once ready()
    holds; returns (whether it was killed before it ended, its output)."""
    log = tempfile.TemporaryFile()
    process = subprocess.Popen(command, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT,
                               start_new_session=True)
    with log:
        return kill_while(process, ready), read(log)


def read(log):
    log.seek(0)
    return log.read().decode()


def kill_while(process, ready):
    """Whether process was killed, with its session, before it ended."""
    killed = False
    while process.poll() is None:
        if ready():
            kill_session(process.pid)
            killed = True
            break
        time.sleep(0.02)
    process.wait()
    return killed


class KilledMidway(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="faults-")
        self.runs = os.path.join(self.dir, "runs")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def stamps(self):
        return sorted(os.path.basename(p)[:-len(".stamp")]
                      for p in glob.glob(os.path.join(self.runs, "*.stamp")))

    def assert_results_whole(self):
        for path in glob.glob(os.path.join(self.runs, "*.json")) + \
                glob.glob(os.path.join(self.runs, "*.csv")):
            self.assertIsNone(whole(path), path)

    def rerun_after_kill(self, command, total):
        """Kills command after its first finished job, reruns it; returns the rerun's output."""
        killed, out = kill_when(command, lambda: len(self.stamps()) >= 1)
        self.assertTrue(killed, f"ended before it could be killed:\n{out}")
        finished = self.stamps()
        self.assertLess(len(finished), total, "every job had finished when killed")
        self.assert_results_whole()
        rerun = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
        self.assertEqual(rerun.returncode, 0, rerun.stdout + rerun.stderr)
        skipped = sorted(re.findall(r"reproduce: (\S+): up to date, skipped", rerun.stdout))
        done = sorted(re.findall(r"reproduce: (\S+): done in", rerun.stdout))
        self.assertEqual(skipped, finished, "a job finished before the kill was redone")
        self.assertEqual(len(done) + len(skipped), total, rerun.stdout)
        self.assertEqual(self.stamps(), sorted(skipped + done))
        self.assert_results_whole()
        return rerun.stdout

    def test_sweep_killed_midway_then_rerun_counts_each_run_once(self):
        command = [sys.executable, "harness/orchestration", "sweep", "configs/sweeps/tiny.json",
                   "--mpcbench", MPCBENCH, "--out", self.dir, "--jobs", "2"]
        self.rerun_after_kill(command, 2)  # tiny.json zips two runs
        with open(os.path.join(self.dir, "sweep.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        names = [r["run"] for r in rows]
        self.assertEqual(sorted(names), sorted(set(names)))
        self.assertEqual(sorted(names), self.stamps())
        with open(os.path.join(self.dir, "sweep.json")) as f:
            self.assertEqual([r["run"] for r in json.load(f)["rows"]], names)


    def test_reproduce_killed_midway_then_rerun_counts_each_run_once(self):
        # make reproduce's jobs stage (harness/orchestration/reproduce.sh) on three short jobs
        # of its own job format; the figures and report are drawn from the runs
        # afterwards and are rewritten whole on every run.
        jobs = os.path.join(self.dir, "jobs.txt")
        with open(jobs, "w") as f:
            for name, solver in [("a", "agd"), ("b", "ddp"), ("c", "gd")]:
                f.write(f"{{mpcbench}} run configs/circle.json --set solver.name={solver} "
                        f"--set duration_s=0.3 --out {{out}}/{name}.json\n")
        command = ["env", f"REPRODUCE_JOBS={jobs}", "REPRODUCE_JOBS_ONLY=1",
                   "harness/orchestration/reproduce.sh", MPCBENCH, self.dir]
        self.rerun_after_kill(command, 3)


class FailingWrite(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="faults-")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def run_limited(self, limit_kb, duration_s):
        out = os.path.join(self.dir, "run.json")
        return subprocess.run(
            ["bash", "-c", f"trap '' XFSZ; ulimit -f {limit_kb}; exec \"$@\"", "bash", MPCBENCH,
             "run", "configs/circle.json", "--set", f"duration_s={duration_s}", "--out", out],
            cwd=ROOT, capture_output=True, text=True)

    def assert_failed_naming(self, result, name):
        self.assertEqual(result.returncode, 1, result.stderr)
        # The error is one line, the last (progress lines come before it).
        errors = [line for line in result.stderr.splitlines() if line.startswith("mpcbench: ")]
        self.assertEqual(len(errors), 1, result.stderr)
        self.assertTrue(result.stderr.endswith(errors[0] + "\n"), result.stderr)
        self.assertRegex(errors[0], rf"^mpcbench: .*{re.escape(name)}: cannot be written: "
                                    "File too large$")
        self.assertEqual(os.listdir(self.dir), [])

    def test_a_failing_csv_write_exits_one_and_leaves_no_file(self):
        # 300 cycles: a CSV of ~100 kB.
        self.assert_failed_naming(self.run_limited(32, 0.3), "run.csv")

    def test_a_failing_metrics_write_after_the_csv_exits_one_and_leaves_no_file(self):
        # One cycle: a CSV of under 1 kB, a metrics file of over 2 kB.
        self.assert_failed_naming(self.run_limited(2, 0.001), "run.json")


if __name__ == "__main__":
    unittest.main()
