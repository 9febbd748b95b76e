#!/usr/bin/env bash
# A short mutation check (docs/mutation.md): each mutation below is applied to a scratch
# copy of the source tree (build-mutation/tree, the working tree itself is never edited),
# built into build-mutation/build and run through ctest. A mutation is "killed" when at
# least one test fails. Exits non-zero if any mutation survives (or does not apply).
#
#   tests/mutation/run.sh                   all mutations
#   tests/mutation/run.sh rk4 law           only those named
#   tests/mutation/run.sh --check-patterns  only that each mutation still applies to its
#                                           file (no build; ctest runs it, so that a
#                                           change of the code cannot leave one stale)
#   JOBS=2 (default) sets the build and ctest parallelism.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/build-mutation
tree=$out/tree
build=$out/build
jobs=${JOBS:-2}
export CCACHE_DIR=${CCACHE_DIR:-/work/.ccache}

# name | file | sed expression | what it breaks
mutations=(
  "law|include/tstune/control/surface_law.h|s/      v -= (g.zeta2 \* SigPowerScale/      v += (g.zeta2 * SigPowerScale/|sign of the time-synchronized reaching law (v += instead of v -=)"
  "pid-integral|include/tstune/control/pid_law.h|s/- kp_ \* in.e\[i\] - ki_ \* z\[i\];/- kp_ * in.e[i] + ki_ * z[i];/|PID: the integral term's sign (v += ki z)"
  "pid-rate|include/tstune/control/pid_law.h|s/out.state_rate\[i\] = in.e\[i\];/out.state_rate[i] = -in.e[i];/|PID: the integrator's rate z' = -e"
  "boundary-layer|include/tstune/control/boundary_layer_law.h|s/- k_ \* std::clamp(s \/ phi_, -1.0, 1.0);/+ k_ * std::clamp(s \/ phi_, -1.0, 1.0);/|sliding mode: the switching term's sign"
  "super-twisting|include/tstune/control/super_twisting_law.h|s/out.state_rate\[i\] = -k2_ \* sign;/out.state_rate[i] = k2_ * sign;/|super-twisting: w' = +k2 sign(s)"
  "neural-leak|include/tstune/control/neural_blf_law.h|s/(basis\[j\] \* z2 - sigma_ \* w\[j\])/(basis[j] * z2 + sigma_ * w[j])/|neural BLF: sigma-modification's sign (the weights grow)"
  "neural-barrier|include/tstune/control/neural_blf_law.h|s/gap > 0.0 ? z1 \/ gap/gap > 0.0 ? -z1 \/ gap/|neural BLF: the barrier term pushes towards kb"
  "nftsm-adapt|include/tstune/control/adaptive_nftsm_law.h|s/(std::abs(s) > mu_ ? 1.0 : -1.0)/(std::abs(s) > mu_ ? -1.0 : 1.0)/|adaptive NFTSM: the gain shrinks outside the band and grows inside"
  "law-state-rk4|src/sim/simulation_impl.h|s/if (ok \&\& kLawState) z_ += (h \/ 6.0) \* (zk1_ + 2.0 \* zk2_ + 2.0 \* zk3_ + zk4_);/if (ok \&\& kLawState) z_ += h * zk1_;/|ideal mode: the law's state stepped by forward Euler instead of with the RK4 state"
  "law-state-stages|src/sim/simulation_impl.h|s/  stage(z_stage_, zk2_);/  stage(z_, zk2_);/|ideal mode: the second RK4 stage reads the law's state at the step's start"
  "law-state-euler|src/sim/simulation_impl.h|s/if (law_states_ > 0) z_ += ts \* zk1_;/if (law_states_ > 0) z_ += 0.5 * ts * zk1_;/|sampled mode: the law's state stepped by half a sample period"
  "observer|include/tstune/control/observer.h|s/x_tilde_rate = -coefficient \* x_tilde;/x_tilde_rate = coefficient * x_tilde;/|sign of the observer's error dynamics (x~' = +k x~)"
  "band|src/sim/metrics.cc|s/std::abs(tr.e(joint, k)) <= band) --k;/std::abs(tr.e(joint, k)) >= band) --k;/|metrics: the band test reversed (inside <-> outside eps_rel * peak)"
  "interpolation|src/sim/metrics.cc|s/const double fraction = (a - band) \/ (a - b);/const double fraction = (band - b) \/ (a - b);/|metrics: the band crossing interpolated from the wrong end"
  "smooth-band|src/sim/smooth_metrics.cc|s/const double scale = 1.0 \/ (edge_width \* band);/const double scale = 2.0 \/ (edge_width * band);/|smooth metrics: the band's logistic edge twice as steep as its definition"
  "soft-spread|src/sim/smooth_metrics.cc|s/SoftMax(times, o.spread_temperature) + SoftMax(-times, o.spread_temperature)/SoftMax(times, o.spread_temperature) - SoftMax(-times, o.spread_temperature)/|smooth metrics: soft max plus soft min instead of their difference"
  "anchor|src/optim/local_view.h|s/offsets_\[c\] = start.constraints\[c\] - start.smooth_constraints\[c\];/offsets_[c] = 0.0;/|local stage: the smooth constraints not shifted onto the exact ones at its start"
  "polish-step|src/optim/polish_stage.cc|s/s.initial_step = options.polish_step;/s.initial_step = 0.0;/|polish stage: tuning.polish.step ignored (NLopt's default first step)"
  "polish-count|src/optim/polish_stage.cc|s/s.own_count_only = true;/s.own_count_only = false;/|polish stage: NLopt's count (repeats included) ends a search before its budget"
  "surrogate-restart|src/optim/surrogate_island.cc|s/      if (step < converged_step \&\& final_from < 0 \&\& island->count < budget) {/      if (false) {/|surrogate island: a converged run never gives way to a fresh design"
  "surrogate-crossover|src/optim/surrogate_island.cc|s/constexpr double kCrossover = 0.5;/constexpr double kCrossover = 0.0;/|surrogate island: a restart's design is a plain Latin hypercube, not crossed with the best point"
  "surrogate-cross-early|src/optim/surrogate_island.cc|s/constexpr int kRunsBeforeCrossing = 2;/constexpr int kRunsBeforeCrossing = 1;/|surrogate island: the second run's design already crossed with the first run's best"
  "surrogate-final|src/optim/surrogate_island.cc|s/        if (run >= 1 \&\& static_cast<double>(budget - island->count) < mean_run) {/        if (false) {/|surrogate island: a fresh run starts however little budget is left, the best run is never continued"
  "surrogate-restore|src/optim/surrogate_island.cc|s/          u = std::move(kept.u), e = std::move(kept.e), best = kept.best;  \/\/ no restart follows//|surrogate island: at the end of the budget the last run goes on instead of the best one"
  "surrogate-batch|src/optim/surrogate_island.cc|s/std::min<long>(island->batch, budget - island->count)/std::min<long>(2, budget - island->count)/|surrogate island: tuning.global.batch ignored (always 2)"
  "screening-dt|src/tuning/tuning_cost.cc|s/    coarse.back().dt = s.sample_period();/    coarse.back().dt = s.dt;/|screening: the stand-in integrated at the config's own step, not one step per sample"
  "screening-leads|src/optim/global_stage.cc|s/      if (i == 0) s.leads = leads.points, s.lead_evaluations = leads.evaluations;/      (void)leads;/|screening: island 0 ignores the screening stage's leads and designs its own first run"
  "surrogate-halvings|src/optim/surrogate_island.cc|s/const double converged_step = std::ldexp(kStepStart, -island->halvings_to_converge);/const double converged_step = kStepMin;/|surrogate: every run converges at 0.2/64, the stand-in's at 0.2/16 ignored"
  "python-views|python/src/simulate_binding.cc|s/{static_cast<py::ssize_t>(n \* sizeof(double)), sizeof(double)}/{sizeof(double), static_cast<py::ssize_t>(n * sizeof(double))}/|Python: simulate's trajectory views read the storage transposed"
  "python-batch|python/src/cost_binding.cc|s/    c(i) = e\[i\].cost;/    c(i) = e[0].cost;/|Python: every row of Cost.batch gets the first point's cost"
  "armature|src/model/chain_dynamics.h|s/    mass(i, i) = Project(joint\[i\], column) + joint\[i\].armature;/    mass(i, i) = Project(joint[i], column);/|model: the joints' armature left off M's diagonal"
  "lane-ulp|src/model/two_link_lanes.cc|s/const V e = hn::Exp(d, hn::Mul(hn::Set(d, -2.0), m));/const V e = hn::Exp(d, hn::Mul(hn::Set(d, -2.0000000000001), m));/|batched engine: the plant's friction tanh off by 5e-14 (the engines no longer share their bits)"
  "group-drop|src/parallel/job_groups.cc|s/    for (long g = 0, at = 0; g < count; ++g) {/    for (long g = 0, at = 0; g < count - (count > 1); ++g) {/|dispatch: a case's last group of jobs left out when it has several"
  "rk4|src/sim/simulation_impl.h|s/x_ += (h \/ 6.0) \* (k1_ + 2.0 \* k2_ + 2.0 \* k3_ + k4_);/x_ += (h \/ 6.0) * (k1_ + 3.0 * k2_ + k3_ + k4_);/|RK4 weights (1,3,1,1)/6 instead of (1,2,2,1)/6"
)

if [[ ${1:-} == --check-patterns ]]; then
  stale=0
  for m in "${mutations[@]}"; do
    IFS='|' read -r name file expression description <<<"$m"
    if [[ ! -f $root/$file ]] || sed -e "$expression" "$root/$file" | cmp -s - "$root/$file"; then
      echo "[$name] does not apply to $file: $expression"
      stale=$((stale + 1))
    fi
  done
  [[ $stale -eq 0 ]] && echo "every mutation applies (${#mutations[@]})"
  exit $((stale > 0))
fi

selected=("$@")
wanted() {
  [[ ${#selected[@]} -eq 0 ]] && return 0
  local n
  for n in "${selected[@]}"; do [[ $n == "$1" ]] && return 0; done
  return 1
}

# The scratch tree: the working tree's files (tracked and new, not ignored), as they are
# now. Only files that differ are copied, with a fresh mtime, so that make rebuilds what
# depends on them (and ccache serves the unmutated objects again).
sync_tree() {
  mkdir -p "$tree"
  local f
  while IFS= read -r -d '' f; do
    [[ -f $root/$f ]] || continue
    if ! cmp -s "$root/$f" "$tree/$f"; then
      mkdir -p "$(dirname "$tree/$f")"
      cp "$root/$f" "$tree/$f"
    fi
  done < <(cd "$root" && git ls-files --cached --others --exclude-standard -z)
}

configure() {
  # ccache when the machine has it (apt-get install ccache); without it every rebuild is whole.
  local launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$tree" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
    -DTSTUNE_BUILD_BENCHMARKS=OFF -DTSTUNE_REVISION=mutation >"$out/configure.log" 2>&1
}

# Builds and tests; prints the names of the failing tests, one a line. Returns 1 if the build fails.
build_and_test() {
  local log=$1
  if ! cmake --build "$build" -j"$jobs" >"$log.build" 2>&1; then return 1; fi
  # A failing test is run again, up to twice: a timing-sensitive test that fails once under
  # load (TuneCommand.ReplaysARunOfTheSameConfigAndRefusesAnother, tests/optim) must not
  # count as a kill, nor make the baseline red.
  ctest --test-dir "$build" -j"$jobs" --repeat until-pass:3 >"$log.ctest" 2>&1 || true
  # ctest lists them as "<TAB> 51 - Suite.Name (Failed)" (or Timeout, Subprocess aborted, ...).
  sed -nE 's/^[[:space:]]*[0-9]+ - (.*) \(([A-Za-z ]+)\)$/\1/p' "$log.ctest"
}

mkdir -p "$out"
sync_tree
configure
echo "baseline: building and testing the unmutated tree"
baseline_failures=$(build_and_test "$out/baseline") || { echo "baseline build failed: $out/baseline.build"; exit 2; }
if [[ -n $baseline_failures ]]; then
  echo "baseline has failing tests, mutation results would mean nothing:"
  echo "$baseline_failures"
  exit 2
fi

survivors=0
summary=()
for m in "${mutations[@]}"; do
  IFS='|' read -r name file expression description <<<"$m"
  wanted "$name" || continue
  sync_tree
  before=$(md5sum <"$tree/$file")
  sed -i -e "$expression" "$tree/$file"
  if [[ $(md5sum <"$tree/$file") == "$before" ]]; then
    echo "[$name] DID NOT APPLY to $file (the code changed?): $expression"
    summary+=("$name: did not apply")
    survivors=$((survivors + 1))
    continue
  fi
  echo "[$name] $description ($file)"
  if ! failures=$(build_and_test "$out/$name"); then
    echo "[$name] the mutant does not build (see $out/$name.build): counted as killed"
    summary+=("$name: killed (does not build)")
    continue
  fi
  if [[ -z $failures ]]; then
    echo "[$name] SURVIVED: every test passes"
    summary+=("$name: SURVIVED")
    survivors=$((survivors + 1))
  else
    count=$(grep -c . <<<"$failures")
    echo "[$name] killed by $count test(s):"
    sed 's/^/    /' <<<"$failures"
    summary+=("$name: killed ($count)")
  fi
done
sync_tree  # leave the scratch tree unmutated

echo
echo "summary:"
printf '  %s\n' "${summary[@]}"
if [[ $survivors -gt 0 ]]; then
  echo "$survivors mutation(s) survived or did not apply"
  exit 1
fi
echo "every mutation was killed"
