#!/usr/bin/env python3
"""MPI against threads on one machine (issue 12; docs/scaling.md).

Runs, on configs/robust.json (16 scenarios), side by side and --repeats times each:

1. dispatch_bench: batches of random gain sets, every scenario each, through
   1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1 thread: simulations per second;
2. dispatch_bench --null (scenarios of two steps): the time per batch of the dispatch
   alone, threads against MPI, i.e. the overhead per batch that MPI adds;
3. the tuner's own serial work: `tstune tune` on the null scenarios, wall time per
   evaluation, which rank 0 spends between batches whatever the rank count;
4. `tstune tune configs/robust.json --budget B` on 1 rank x 2 threads and on 2 ranks x
   1 thread: wall time, simulations per second, and whether the two histories hold the
   same records (points and costs to the bit).

Prints a Markdown table of medians. Needs build/ (cmake --build build) and mpirun.
    tests/bench/mpi_bench.py                    # about 10 minutes on a 2-core machine
    tests/bench/mpi_bench.py --repeats 1 --budget 24
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.join(ROOT, "build")
CONFIG = os.path.join(ROOT, "configs", "robust.json")
MPIRUN = ["mpirun", "--oversubscribe", "--allow-run-as-root", "-q"]


def run(argv):
    done = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (done.returncode, " ".join(argv), done.stderr[-2000:]))
    return done.stdout


def on(ranks, argv):
    return (MPIRUN + ["-np", str(ranks)] + argv) if ranks > 1 else argv


def dispatch(ranks, threads, extra):
    line = run(on(ranks, [os.path.join(BUILD, "tests", "bench", "dispatch_bench"), "--config", CONFIG,
                          "--threads", str(threads)] + extra)).strip().splitlines()[-1]
    return json.loads(line)


def records(history):
    out = []
    with open(history) as f:
        for line in f:
            record = json.loads(line)
            record.pop("elapsed", None)
            out.append(json.dumps(record, sort_keys=True))
    return sorted(out)


def tune(ranks, threads, args, out):
    argv = [os.path.join(BUILD, "tstune"), "tune", CONFIG, "--threads", str(threads), "--out", out, "--no-report",
            "--seed", "1"] + args
    start = time.monotonic()
    run(on(ranks, argv))
    return time.monotonic() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--budget", type=int, default=48, help="evaluations of the end-to-end tuning runs")
    parser.add_argument("--points", type=int, default=6, help="gain sets per dispatch batch (x 16 scenarios)")
    parser.add_argument("--batches", type=int, default=3)
    a = parser.parse_args()
    setups = [(1, 1), (1, 2), (2, 1)]
    real = {s: [] for s in setups}
    null = {s: [] for s in setups[1:]}
    serial, wall, same = [], {s: [] for s in setups[1:]}, []
    scratch = tempfile.mkdtemp(prefix="tstune_mpi_bench_")
    try:
        for r in range(a.repeats):
            for s in setups:  # interleaved: each repeat sees the machine in the same state for all three
                real[s].append(dispatch(*s, ["--points", str(a.points), "--batches", str(a.batches), "--seed", str(r + 1)]))
            for s in setups[1:]:
                null[s].append(dispatch(*s, ["--points", "12", "--batches", "50", "--null"]))
            out = os.path.join(scratch, "null%d" % r)
            seconds = tune(1, 1, ["--budget", "240", "--set", "scenario.duration=0.002"], out)
            serial.append(seconds / 240)
            histories = []
            for s in setups[1:]:
                out = os.path.join(scratch, "tune%d_%dx%d" % (r, s[0], s[1]))
                wall[s].append(tune(*s, ["--budget", str(a.budget)], out))
                histories.append(records(os.path.join(out, "history.jsonl")))
            same.append(histories[0] == histories[1])
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    med = statistics.median
    rate = {s: med([x["simulations_per_second"] for x in real[s]]) for s in setups}
    jobs = real[setups[0]][0]["jobs_per_batch"]
    print("robust.json, %d repeats, medians; dispatch batches of %d jobs (%d gain sets x 16 scenarios)\n"
          % (a.repeats, jobs, a.points))
    print("| ranks x threads | simulations/s (dispatch) | vs 1 x 2 | tune --budget %d wall [s] | vs 1 x 2 |"
          % a.budget)
    print("|---|---|---|---|---|")
    span = lambda xs, f: "%s (%s-%s)" % (f % med(xs), f % min(xs), f % max(xs))
    for s in setups:
        rates = [x["simulations_per_second"] for x in real[s]]
        t = wall.get(s)
        print("| %d x %d | %s | %.1f %% | %s | %s |" % (
            s[0], s[1], span(rates, "%.2f"), 100 * rate[s] / rate[(1, 2)],
            span(t, "%.1f") if t else "-", "%.1f %%" % (100 * med(wall[(1, 2)]) / med(t)) if t else "-"))
    n12 = med([x["median_batch_ms"] for x in null[(1, 2)]])
    n21 = med([x["median_batch_ms"] for x in null[(2, 1)]])
    print("\ndispatch of a 192-job batch of two-step simulations: %.3f ms on 1 x 2 threads, %.3f ms on 2 ranks x 1;"
          " MPI adds %.3f ms per batch" % (n12, n21, n21 - n12))
    print("rank 0's serial work (search, history) per evaluation: %.3f ms (tstune tune on null scenarios, 1 thread)"
          % (1e3 * med(serial)))
    x = real[(2, 1)][0]
    print("messages: %d bytes per job sent, %d bytes per result returned (2 joints)"
          % (x["job_message_bytes"], x["result_message_bytes"]))
    print("histories of 1 x 2 and 2 x 1 hold the same records: %s" % ("yes" if all(same) else "NO"))
    model(1.0 / rate[(1, 1)], med(serial), max(0.0, n21) / 192e3)
    return 0 if all(same) else 1


def model(t_sim, s0, c_job, scenarios=16):
    """The expected speed-up on P cores of one generation of lam gain sets (docs/scaling.md):
    T_1 = lam s0 + J t_sim, T_P = lam s0 + max(ceil(J / P) t_sim, J c_job), J = lam S jobs,
    with t_sim the time of one simulation, s0 rank 0's serial work per evaluation and c_job
    rank 0's dispatch work per job (both measured above)."""
    print("\nmodel (t_sim %.1f ms, s0 %.3f ms, c_job %.1f us, S = %d scenarios): speed-up over one core"
          % (1e3 * t_sim, 1e3 * s0, 1e6 * c_job, scenarios))
    print("\n| gain sets per batch | jobs | 8 cores | 64 cores | 512 cores |")
    print("|---|---|---|---|---|")
    for lam in (11, 22, 44, 176):
        jobs = lam * scenarios
        one = lam * s0 + jobs * t_sim
        cells = []
        for cores in (8, 64, 512):
            many = lam * s0 + max(-(-jobs // cores) * t_sim, jobs * c_job)
            cells.append("%.1f (%.0f %%)" % (one / many, 100 * one / many / cores))
        print("| %d | %d | %s |" % (lam, jobs, " | ".join(cells)))


if __name__ == "__main__":
    sys.exit(main())
