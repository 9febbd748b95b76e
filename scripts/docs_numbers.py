#!/usr/bin/env python3
"""Regenerates every number of README.md's result tables from the committed data.

Each table (and each sentence with measured figures) of the README sits between
`<!-- numbers:NAME -->` and `<!-- /numbers:NAME -->`. This script computes the text of
every block from the repository itself:

  ideal    `tstune simulate configs/paper.json` (and the element-wise law via --set):
           the paper's claims in ideal mode;
  sampled  `tstune simulate configs/paper-sampled.json`, with the paper's gains and with
           `--gains tuning_runs/paper-sampled/gains.json`, and that run's summary.json;
  ur5      the same for configs/ur5.json and tuning_runs/ur5/, the effort limits from
           `tstune model configs/ur5.json --json`;
  robust   tuning_runs/robust/gains.json (the metrics of both gain sets on each of its
           16 scenarios) and summary.json.
  laws-*   tuning_runs/laws-<config>/<law>/gains.json of a committed compare-laws run:
           one cost (normalised by the time-synchronized baseline), untuned and tuned.

  scripts/docs_numbers.py            print the blocks it computes
  scripts/docs_numbers.py --check    exit 1, with a unified diff, when a document differs
  scripts/docs_numbers.py --write    rewrite the blocks in place

The documents are README.md and docs/results.md; a block may be in either or both.

`--binary PATH` (default build/tstune) and `--root PATH` (default: the repository this
script is in). --check also fails on a figure with three or more decimals outside every
block and code span, so that no measured number is left where this script cannot
regenerate it. Every figure is written with 4 significant digits. Standard library only;
the simulations are deterministic, so the output is too.
"""

import argparse
import difflib
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import textwrap

BLOCK = re.compile(r"<!-- numbers:([a-z0-9_-]+) -->\n(.*?)<!-- /numbers:\1 -->", re.S)


def fmt(x):
    """x with 4 significant digits: fixed point from 1e-3 to 1e4, else 1.234e-05."""
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    if x == 0:
        return "0"
    mantissa, exponent = f"{x:.3e}".split("e")
    exponent = int(exponent)
    if -3 <= exponent < 4:
        return f"{float(mantissa) * 10.0 ** exponent:.{max(0, 3 - exponent)}f}"
    return f"{mantissa}e{exponent:+03d}"


def ratio(new, old):
    """new / old, 4 significant digits; blank when either is missing."""
    if new is None or old is None:
        return ""
    return fmt(new / old)


def paragraph(text):
    return "\n" + textwrap.fill(text, width=88) + "\n"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


class Repo:
    def __init__(self, binary, root):
        self.binary = os.path.abspath(binary)
        self.root = os.path.abspath(root)
        self.tmp = tempfile.TemporaryDirectory(prefix="docs_numbers.")
        self.runs = 0

    def run(self, args):
        result = subprocess.run([self.binary] + args, cwd=self.root, capture_output=True,
                                text=True)
        if result.returncode != 0:
            sys.exit(f"docs_numbers: `tstune {' '.join(args)}` failed "
                     f"(exit {result.returncode}):\n{result.stderr}")
        return result.stdout

    def simulate(self, config, gains=None, sets=()):
        """metrics.json of `tstune simulate CONFIG [--gains G] [--set P=V]... --out DIR`."""
        self.runs += 1
        out = os.path.join(self.tmp.name, f"run{self.runs}")
        args = ["simulate", config, "--out", out]
        if gains:
            args += ["--gains", gains]
        for s in sets:
            args += ["--set", s]
        self.run(args)
        with open(os.path.join(out, "metrics.json")) as f:
            return json.load(f)

    def model(self, config):
        return json.loads(self.run(["model", config, "--json"]))

    def json(self, path):
        with open(os.path.join(self.root, path)) as f:
            return json.load(f)


def converged_times(m):
    return [t for t in m["convergence_time"] if t is not None]


def block_ideal(repo):
    m = repo.simulate("configs/paper.json")
    elementwise = repo.simulate("configs/paper.json", sets=["controller.law=elementwise"])
    n = len(m["iae"])
    rows = [
        ["convergence time [s]"] + [fmt(t) for t in m["convergence_time"]],
        ["IAE [rad s]"] + [fmt(x) for x in m["iae"]],
        ["max \\|e\\| after the faults [rad]"]
        + [fmt(max(p["max_error"][j] for p in m["post_fault"])) for j in range(n)],
    ]
    text = table(["ideal mode, paper gains"] + [f"joint {j + 1}" for j in range(n)], rows)
    bound = m["settling_bound"]
    text += paragraph(
        f"Both joints arrive within {fmt(m['sync_spread'])} s of each other (the"
        f" element-wise contrast law: {fmt(elementwise['sync_spread'])} s). The fixed-time"
        f" certificate, T1 + T2 = {fmt(bound['reaching'])} + {fmt(bound['sliding'])} ="
        f" {fmt(bound['total'])} s, is a bound, not a prediction.")
    return text


def gain_rows(paper, tuned, limits=None):
    """Rows of a paper-gains against tuned-gains table of one scenario."""
    def spread_row(m):
        return fmt(m["sync_spread"])

    def times(m):
        t = converged_times(m)
        if fmt(min(t)) == fmt(max(t)):
            return "all at " + fmt(min(t))
        return fmt(min(t)) + " to " + fmt(max(t))

    rows = [
        ["IAE total [rad s]", fmt(paper["iae_total"]), fmt(tuned["iae_total"]),
         ratio(tuned["iae_total"], paper["iae_total"])],
        ["post-fault max \\|e\\| [rad]", fmt(paper["post_fault_max_error"]),
         fmt(tuned["post_fault_max_error"]),
         ratio(tuned["post_fault_max_error"], paper["post_fault_max_error"])],
        ["sync spread [s]", spread_row(paper), spread_row(tuned),
         ratio(tuned["sync_spread"], paper["sync_spread"])],
        ["convergence times [s]", times(paper), times(tuned), ""],
    ]
    if limits is None:
        rows.append(["peak \\|tau\\| [N m]", fmt(max(paper["torque_peak"])),
                     fmt(max(tuned["torque_peak"])),
                     ratio(max(tuned["torque_peak"]), max(paper["torque_peak"]))])
    else:
        def share(m):
            return max(p / l for p, l in zip(m["torque_peak"], limits))
        rows.append(["largest peak \\|tau\\| / its joint's limit", fmt(share(paper)),
                     fmt(share(tuned)), ""])
    rows += [
        ["torque effort [N^2 m^2 s]", fmt(paper["torque_effort"]),
         fmt(tuned["torque_effort"]), ratio(tuned["torque_effort"], paper["torque_effort"])],
        ["torque variation [N m]", fmt(sum(paper["torque_tv"])), fmt(sum(tuned["torque_tv"])),
         ratio(sum(tuned["torque_tv"]), sum(paper["torque_tv"]))],
    ]
    return rows


def cost_row(summary):
    return ["tuning cost", fmt(summary["baseline"]["cost"]), fmt(summary["result"]["cost"]),
            ratio(summary["result"]["cost"], summary["baseline"]["cost"])]


def block_sampled(repo):
    paper = repo.simulate("configs/paper-sampled.json")
    tuned = repo.simulate("configs/paper-sampled.json",
                          gains="tuning_runs/paper-sampled/gains.json")
    summary = repo.json("tuning_runs/paper-sampled/summary.json")
    rows = gain_rows(paper, tuned) + [cost_row(summary)]
    text = table(["sampled mode, 1 kHz", "paper gains", "tuned gains", "tuned / paper"], rows)
    runs = re.search(r"\((\d+) runs", summary["screen"]["termination"])
    text += paragraph(
        f"The committed run (seed {summary['seed']}) spent"
        f" {summary['screen']['evaluations']} stand-in evaluations (each counted as"
        f" {fmt(summary['screen']['cost_ratio'])} of an evaluation) in"
        f" {runs.group(1) if runs else '?'} runs, {summary['screen_full']['evaluations']}"
        f" evaluations of their best points and {summary['global']['evaluations']} in the"
        f" global stage.")
    return text


def block_ur5(repo):
    paper = repo.simulate("configs/ur5.json")
    tuned = repo.simulate("configs/ur5.json", gains="tuning_runs/ur5/gains.json")
    limits = [j["effort_limit"] for j in repo.model("configs/ur5.json")["joints"]]
    summary = repo.json("tuning_runs/ur5/summary.json")
    rows = gain_rows(paper, tuned, limits) + [cost_row(summary)]
    return table(["UR5, sampled mode, 1 kHz", "paper gains", "tuned gains", "tuned / paper"], rows)


def block_robust(run):
    """The means over a committed robust run's scenarios, paper gains against its gains."""
    return lambda repo: robust_table(repo, run)


def robust_table(repo, run):
    gains = repo.json(f"tuning_runs/{run}/gains.json")
    summary = repo.json(f"tuning_runs/{run}/summary.json")
    n = len(gains["scenarios"])

    def metrics(which):
        return [s[which] for s in gains["scenarios"]]

    def mean(which, f):
        return statistics.fmean(f(m) for m in metrics(which))

    def spread(which):
        values = [m["sync_spread"] for m in metrics(which)]
        missing = values.count(None)
        if missing:
            return f"a joint never settles on {missing} of {n}"
        return fmt(statistics.fmean(values))

    rows = []
    for label, f in [("IAE total [rad s]", lambda m: m["iae_total"]),
                     ("post-fault max \\|e\\| [rad]", lambda m: m["post_fault_max_error"]),
                     ("peak \\|tau\\| [N m]", lambda m: max(m["torque_peak"])),
                     ("torque effort [N^2 m^2 s]", lambda m: m["torque_effort"]),
                     ("torque variation [N m]", lambda m: sum(m["torque_tv"]))]:
        before, after = mean("baseline", f), mean("tuned", f)
        rows.append([label, fmt(before), fmt(after), ratio(after, before)])
    rows.insert(2, ["sync spread [s]", spread("baseline"), spread("tuned"), ""])
    rows.append(cost_row(summary))
    return table([f"mean of {n} scenarios", "paper gains", "robust-tuned", "tuned / paper"], rows)


# The committed single runs: the command that made each (from the repository root).
RUNS = [("paper-sampled", "tune configs/paper-sampled.json --threads 2"),
        ("robust", "tune configs/robust.json --threads 2"),
        ("ur5", "tune configs/ur5.json --threads 2"),
        ("ur5-robust", "tune configs/ur5-robust.json --threads 2")]


def duration(seconds):
    minutes, rest = divmod(round(seconds), 60)
    return f"{minutes} min {rest} s" if minutes else f"{fmt(seconds)} s"


def block_runs(repo):
    """What each committed run spent and found, from its summary.json."""
    rows = []
    for run, command in RUNS:
        summary = repo.json(f"tuning_runs/{run}/summary.json")
        stages = [k for k in ("screen", "screen_full", "global", "polish", "local") if k in summary]
        wall = sum(summary[k]["wall_time"] for k in stages)
        evaluations = summary["global"]["evaluations"] + summary.get("screen_full", {}).get("evaluations", 0)
        stand_in = summary["screen"]["evaluations"] if "screen" in summary else 0
        rows.append([f"`tuning_runs/{run}`", f"`tstune {command}`", str(summary["seed"]),
                     str(evaluations), str(stand_in), summary.get("engine", "scalar"),
                     duration(wall), fmt(summary["result"]["cost"])])
    return table(["run", "command", "seed", "evaluations of the cost", "of the stand-in", "engine",
                  "wall time", "cost"], rows)


LAWS = ["time_synchronized", "elementwise", "computed_torque_pid", "sliding_mode",
        "super_twisting", "neural_blf", "adaptive_nftsm"]


def block_laws(comparison):
    """One row per law of a committed compare-laws run: one cost, untuned and tuned."""
    def make(repo):
        rows, costs = [], {}
        for law in LAWS:
            gains = repo.json(f"tuning_runs/{comparison}/{law}/gains.json")
            costs[law] = (gains["cost"]["baseline"], gains["cost"]["tuned"])
            m = gains["scenarios"][0]["tuned"]
            spread = m["sync_spread"]
            rows.append([f"`{law}`", fmt(gains["cost"]["baseline"]), fmt(gains["cost"]["tuned"]),
                         fmt(m["iae_total"]), fmt(spread) if spread is not None else "inf",
                         fmt(m["post_fault_max_error"]), fmt(max(m["torque_peak"])),
                         fmt(sum(m["torque_tv"]))])
        tuned = sorted(LAWS, key=lambda law: costs[law][1])
        untuned = sorted(LAWS, key=lambda law: costs[law][0])
        def percent(law):
            x = 100.0 * (costs[law][1] / costs[tuned[0]][1] - 1.0)
            return f"{x:.0f}%" if x >= 10 else f"{x:.2g}%"
        excess = [f"`{law}` {percent(law)}" for law in tuned[1:]]
        rank = untuned.index("time_synchronized") + 1
        text = (f"Tuned, `{tuned[0]}` has the lowest cost; the others cost more by: "
                f"{', '.join(excess)}. Untuned (each law's defaults, the paper's gains for the "
                f"paper's law), `{untuned[0]}` has the lowest cost and `time_synchronized` is "
                f"number {rank} of {len(LAWS)}.")
        return table(["law", "cost untuned", "cost tuned", "IAE [rad s]", "sync spread [s]",
                      "post-fault max \\|e\\| [rad]", "peak \\|tau\\| [N m]",
                      "torque variation [N m]"], rows) + paragraph(text)
    return make


BLOCKS = {
    "laws-paper-sampled": block_laws("laws-paper-sampled"),
    "laws-ur5": block_laws("laws-ur5"),
    "ideal": block_ideal,
    "sampled": block_sampled,
    "ur5": block_ur5,
    "robust": block_robust("robust"),
    "ur5-robust": block_robust("ur5-robust"),
    "runs": block_runs,
}

STRAY = re.compile(r"(?<![\w.])\d+\.\d{3,}(?:e[-+]?\d+)?|(?<![\w.])\d+(?:\.\d+)?e[-+]?\d+")


def stray_figures(readme):
    """Figures with three or more decimals (or an exponent) outside blocks and code."""
    text = BLOCK.sub("", readme)
    text = re.sub(r"^(    |\t).*$", "", text, flags=re.M)   # indented code blocks
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)
    text = re.sub(r"\]\([^)]*\)", "]", text)                   # link targets
    return STRAY.findall(text)


# The documents whose blocks this script keeps: each block is in one of them or both (at
# most once in each), so that no table of either is copied by hand.
DOCUMENTS = ("README.md", "docs/results.md")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true",
                      help="exit 1 with a diff when a document differs from what is computed")
    mode.add_argument("--write", action="store_true", help="rewrite the documents' blocks")
    parser.add_argument("--binary", default=None, help="the tstune binary (build/tstune)")
    parser.add_argument("--root", default=os.path.dirname(here), help="the repository root")
    args = parser.parse_args()
    root = os.path.abspath(args.root)
    binary = args.binary or os.path.join(root, "build", "tstune")
    texts = {}
    for name in DOCUMENTS:
        with open(os.path.join(root, name)) as f:
            texts[name] = f.read()

    repo = Repo(binary, root)
    if not args.check and not args.write:
        for name, compute in BLOCKS.items():
            print(f"<!-- numbers:{name} -->\n{compute(repo)}<!-- /numbers:{name} -->\n")
        return 0

    used = set()
    for document, text in texts.items():
        names = [m.group(1) for m in BLOCK.finditer(text)]
        unknown = [n for n in names if n not in BLOCKS]
        if unknown or len(set(names)) != len(names):
            print(f"docs_numbers: {document} has the blocks {names}; unknown {unknown}; "
                  f"each may appear once")
            return 1
        used.update(names)
    unused = [n for n in BLOCKS if n not in used]
    if unused:
        print(f"docs_numbers: no document has the blocks {unused}")
        return 1
    computed = {name: BLOCKS[name](repo) for name in sorted(used)}

    differs = []
    for document, text in texts.items():
        for m in BLOCK.finditer(text):
            name, current = m.group(1), m.group(2)
            if current != computed[name]:
                differs.append(f"{document} {name}")
                if args.check:
                    sys.stdout.writelines(difflib.unified_diff(
                        current.splitlines(True), computed[name].splitlines(True),
                        f"{document} (numbers:{name})", f"computed (numbers:{name})"))
        if args.write:
            new = BLOCK.sub(lambda m: f"<!-- numbers:{m.group(1)} -->\n{computed[m.group(1)]}"
                                      f"<!-- /numbers:{m.group(1)} -->", text)
            if new != text:
                with open(os.path.join(root, document), "w") as f:
                    f.write(new)
    if args.write:
        print(f"docs_numbers: rewrote {', '.join(differs) or 'nothing'}")
        return 0

    stray = stray_figures(texts["README.md"])
    if stray:
        print(f"docs_numbers: figures outside every numbers block of README.md: {', '.join(stray)}")
    if differs:
        print(f"docs_numbers: differs from the computed numbers: "
              f"{', '.join(differs)} (scripts/docs_numbers.py --write updates them)")
    if differs or stray:
        return 1
    print(f"docs_numbers: {len(used)} blocks up to date ({', '.join(sorted(used))})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
