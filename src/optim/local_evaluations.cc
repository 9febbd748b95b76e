#include "optim/local_evaluations.h"

namespace tstune {

LocalEvaluations::LocalEvaluations(const Problem& problem, Evaluator* evaluator, StageSummary* summary, double fd_step,
                                   int threads, long budget)
    : evaluator_(evaluator),
      summary_(summary),
      threads_(threads),
      lo_(problem.LowerBounds()),
      hi_(problem.UpperBounds()),
      step_(fd_step * (hi_ - lo_)),
      budget_(budget),
      last_sweep_{ProbeSet(lo_, lo_, hi_, step_, false), {}} {}

const Evaluation* LocalEvaluations::FindCentre(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd clamped = z.cwiseMax(lo_).cwiseMin(hi_);
  for (auto it = centres_.rbegin(); it != centres_.rend(); ++it) {
    if (it->first == clamped) return &it->second;
  }
  return nullptr;
}

ProbedEvaluations LocalEvaluations::Evaluate(const Eigen::VectorXd& z_in, bool with_probes) {
  ProbedEvaluations out{ProbeSet(z_in, lo_, hi_, step_, with_probes), {}};
  const std::vector<Eigen::VectorXd>& points = out.probes.points();
  const Eigen::VectorXd& z = out.probes.centre();
  if (with_probes && has_last_sweep_ && last_sweep_.probes.centre() == z) return last_sweep_;
  const Evaluation* known = FindCentre(z);
  if (known && !with_probes) {
    out.evaluations = {*known};
    return out;
  }
  const size_t first = known ? 1 : 0;
  const std::vector<Eigen::VectorXd> fresh_points(points.begin() + static_cast<long>(first), points.end());
  if (count_ + static_cast<long>(fresh_points.size()) > budget_) {
    budget_spent_ = true;
    throw LocalBudgetSpent{};
  }
  const std::vector<Evaluation> fresh = evaluator_->Run(Stage::kLocal, 0, count_, fresh_points, threads_, summary_);
  count_ += static_cast<long>(fresh_points.size());
  for (size_t p = 0; p < fresh_points.size(); ++p) best_.Offer(fresh_points[p], fresh[p]);
  if (known) out.evaluations.push_back(*known);
  out.evaluations.insert(out.evaluations.end(), fresh.begin(), fresh.end());
  if (!known) centres_.emplace_back(z, out.centre());
  if (with_probes) {
    last_sweep_ = out;
    has_last_sweep_ = true;
  }
  return out;
}

}  // namespace tstune
