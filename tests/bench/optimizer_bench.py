#!/usr/bin/env python3
"""Optimizer benchmark: the global algorithms on the project's tuning costs.

Runs `tstune tune` for every (config, entry, seed) at one TOTAL budget (global and local
stages together), then prints per entry the median and worst final cost, the spread of
the final costs (max - min, relative to the median) and the median number of evaluations
needed to come within 2 % of the best cost any run of that config found.

An entry is an algorithm name as tuning.global.algorithm takes it, run ALONE (one
island, no polish or local stage), or "auto" (the default tuner: its islands, and the
polish and local stages as the config says: off by default), or a name with options after colons: "GN_CRS2_LM:islands=2:local" (an
old default: AUGLAG(CRS2) on 2 islands, then Ceres), "PAGMO_CMAES_IPOP:polish:local"
(the polish stage on 0.4 of the budget, as it was in the CMA-ES auto),
"auto:local" (the default with the local stage, off by default), "auto:nolocal" (no
local stage whatever the config says: its evaluations go to the global stage), "auto:polish" (the default with the polish stage, off by default),
"auto:smooth" (the local stage on the smooth stand-ins of the residuals), "auto:batch=8"
(the surrogate island asks for 8 points at a time instead of 2), "auto:screening=0" (no
screening stage; "=0.8": the share of the global stage it takes).

Evaluations needed: every history record gets a place on one clock. The islands are taken
to advance in lockstep, one evaluation each in island order, so island i's k-th record
comes at 1 + sum_j min(k + 1, n_j) (the start point is evaluation 1, n_j the records of
island j); the polish stage's records follow the global ones, the local stage's follow
those. A screening stage (the stand-in searched first, summary.json "screen") comes
before the global stage: its stand-in records count their cost ratio each on the clock,
in the order the file has them, and are not on the curve (their costs are the
stand-in's); its "screen_full" records (its runs' best points on the config's cost) are,
at their place in that order. Only feasible records count.

Runs are kept under --out (one tstune run directory each) and reused: a finished run is
read back, an interrupted one resumed, so the benchmark can be run partially and
completed later. A run read back that another build made is named on stderr ("note:"):
fine for an algorithm whose code did not change, stale for one whose search did. Measure with --threads 1 (the default): the counts and costs do not
depend on it, and sharing a machine does not spoil them; --jobs N runs N at once.

  tests/bench/optimizer_bench.py                       # everything: slow (hours)
  tests/bench/optimizer_bench.py --configs paper-sampled --seeds 1 2 --budget 600 \
      --entries auto PAGMO_CMAES GN_ISRES
"""
import argparse
import concurrent.futures
import functools
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def all_algorithms(tstune, config):
    """The algorithm names tstune offers, from its own error message for an unknown one."""
    out = subprocess.run([tstune, "tune", config, "--set", "tuning.global.algorithm=?", "--out", os.devnull],
                         capture_output=True, text=True)
    text = out.stderr + out.stdout
    marker = "one of "
    if marker not in text:
        sys.exit("cannot read the algorithm names from tstune: " + text.strip())
    return [n.strip() for n in text.split(marker, 1)[1].strip().split(",")]


def parse_entry(entry):
    name, *options = entry.split(":")
    settings = {}
    if name != "auto":
        settings = {"tuning.global.algorithm": name, "tuning.global.islands": "1", "tuning.local.enabled": "false",
                    "tuning.polish.share": "0"}
    for option in options:
        if option == "local":
            settings["tuning.local.enabled"] = "true"
        elif option == "nolocal":
            settings["tuning.local.enabled"] = "false"
        elif option == "nopolish":
            settings["tuning.polish.share"] = "0"
        elif option == "polish":
            settings["tuning.polish.share"] = "0.4"  # the share measured (docs/tuner.md); off by default
        elif option == "smooth":
            settings["tuning.local.residuals"] = "smooth"
        elif option.startswith("islands="):
            settings["tuning.global.islands"] = option.split("=", 1)[1]
        elif option.startswith("batch="):
            settings["tuning.global.batch"] = option.split("=", 1)[1]
        elif option.startswith("screening="):
            settings["tuning.global.screening"] = option.split("=", 1)[1]
        else:
            sys.exit("unknown entry option: " + option)
    return settings


@functools.lru_cache(maxsize=None)
def binary_build(tstune):
    """The build stamp `tstune --version` prints ("tstune 0.1.0 (build abc123)"), or ""."""
    out = subprocess.run([tstune, "--version"], capture_output=True, text=True).stdout
    return out.split("(build ", 1)[1].split(")", 1)[0] if "(build " in out else ""


def finished(summary):
    """A run is finished when its summary exists and does not say it was interrupted."""
    if not os.path.exists(summary):
        return False
    with open(summary) as f:
        return not json.load(f).get("interrupted", False)


def run(tstune, config, entry, seed, budget, threads, out):
    directory = os.path.join(out, os.path.splitext(os.path.basename(config))[0], entry.replace(":", "+"),
                             "budget%s-seed%d" % (budget or "default", seed))
    summary = os.path.join(directory, "summary.json")
    if not finished(summary):
        if os.path.exists(os.path.join(directory, "history.jsonl")):
            command = [tstune, "tune", "--resume", directory, "--threads", str(threads), "--no-report"]
        else:
            command = [tstune, "tune", config, "--seed", str(seed), "--threads", str(threads), "--no-report",
                       "--out", directory]
            if budget:
                command += ["--budget", str(budget)]
            for key, value in parse_entry(entry).items():
                command += ["--set", "%s=%s" % (key, value)]
        print("running:", " ".join(command), file=sys.stderr, flush=True)
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    with open(summary) as f:
        document = json.load(f)
    result = document["result"]
    # Reusing another build's run is how the algorithms whose code did not change stay in
    # the table; for an entry whose search did change (auto, after its plan moved) it is a
    # stale row: say so, and let the reader pick a fresh --out.
    made_by, this_build = document.get("tstune_build", ""), binary_build(tstune)
    if made_by and made_by != this_build:
        print("note: %s was made by build %s, not by %s (build %s)" % (directory, made_by, tstune, this_build),
              file=sys.stderr, flush=True)
    ratio = document.get("screen", {}).get("cost_ratio", 0.0)
    return {"final": result["cost"] if result["feasible"] else float("inf"), "curve": feasible_curve(directory, ratio)}


def feasible_curve(directory, ratio):
    """(evaluation on the lockstep clock, feasible cost) of every feasible record, in clock order;
    ratio: what a screening (stand-in) record costs on that clock."""
    records = []
    with open(os.path.join(directory, "history.jsonl")) as f:
        for line in f:
            try:
                record = json.loads(line)
            except ValueError:
                continue  # a torn last line
            if "stage" in record:
                records.append(record)
    sizes = {}
    for r in records:
        if r["stage"] == "global":
            sizes[r["island"]] = max(sizes.get(r["island"], 0), r["index"] + 1)
    global_total = sum(sizes.values())
    polish_total = sum(1 for r in records if r["stage"] == "polish")
    curve = []
    screening = 0.0  # the screening stage's clock so far, in evaluations of the config's cost
    for r in records:
        if r["stage"] in ("screen", "screen_full"):
            screening += ratio if r["stage"] == "screen" else 1.0
            if r["stage"] == "screen_full" and all(g <= 0.0 for g in r.get("constraints", [])):
                curve.append((1 + screening, r["cost"]))
            continue
        if r["stage"] == "initial":
            clock = 1
        elif r["stage"] == "global":
            k, i = r["index"], r["island"]
            clock = 1 + screening + sum(min(k + (1 if j <= i else 0), n) for j, n in sizes.items())
        elif r["stage"] == "polish":
            clock = 1 + screening + global_total + r["index"] + 1
        else:
            clock = 1 + screening + global_total + polish_total + r["index"] + 1
        if all(g <= 0.0 for g in r.get("constraints", [])):
            curve.append((clock, r["cost"]))
    curve.sort()
    return curve


def evaluations_to_reach(curve, target):
    for clock, cost in curve:
        if cost <= target:
            return clock
    return float("inf")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tstune", default=os.path.join(ROOT, "build", "tstune"))
    parser.add_argument("--configs", nargs="+", default=["paper-sampled", "robust"],
                        help="names under configs/ (or paths)")
    parser.add_argument("--entries", nargs="+", help="default: auto and every algorithm alone")
    parser.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3, 4, 5])
    parser.add_argument("--budget", type=int, help="total evaluations (default: each config's own)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=1,
                        help="runs at once (each on --threads threads); costs and counts do not depend on it")
    parser.add_argument("--within", type=float, default=0.02, help="the 'evaluations needed' tolerance")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "optimizer_bench"))
    args = parser.parse_args()

    for name in args.configs:
        config = name if os.path.exists(name) else os.path.join(ROOT, "configs", name + ".json")
        entries = args.entries or ["auto"] + all_algorithms(args.tstune, config)
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {e: [pool.submit(run, args.tstune, config, e, s, args.budget, args.threads, args.out)
                           for s in args.seeds] for e in entries}
            results = {e: [f.result() for f in fs] for e, fs in futures.items()}
        best = min(r["final"] for rs in results.values() for r in rs)
        best = min([best] + [c for rs in results.values() for r in rs for _, c in r["curve"]])
        print("\n%s, budget %s, seeds %s; best cost of any run %.6g" %
              (name, args.budget or "config's own", " ".join(map(str, args.seeds)), best))
        print("| entry | median final | worst final | spread | median evaluations to within %g %% |" % (100 * args.within))
        print("|---|---|---|---|---|")
        for entry, rs in results.items():
            finals = [r["final"] for r in rs]
            needed = [evaluations_to_reach(r["curve"], best * (1 + args.within)) for r in rs]
            median = statistics.median(finals)
            spread = (max(finals) - min(finals)) / median if median > 0 else float("nan")
            reached = statistics.median(needed)
            print("| %s | %.6g | %.6g | %.2f %% | %s |" % (entry, median, max(finals), 100 * spread,
                                                          "not reached" if reached == float("inf") else "%d" % reached))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
