#include "optim/pagmo_problem.h"

#include <algorithm>
#include <stdexcept>

#include "optim/deb_fitness.h"

namespace tstune {

namespace {

pagmo::vector_double ToPagmo(const Eigen::VectorXd& z) { return pagmo::vector_double(z.data(), z.data() + z.size()); }

}  // namespace

const Evaluation* PagmoEvaluations::Answer(const Eigen::VectorXd& z) const {
  for (const auto& [point, evaluation] : answers_) {
    if (point == z) return &evaluation;
  }
  return nullptr;
}

std::vector<double> PagmoEvaluations::Fitness(const std::vector<Eigen::VectorXd>& points) {
  std::vector<double> out;
  switch (mode_) {
    case Mode::kLookAhead:
      asked_.insert(asked_.end(), points.begin(), points.end());
      return std::vector<double>(points.size(), 0.0);
    case Mode::kEvaluate: {
      const std::vector<Evaluation> fresh = evaluate_(points);
      answers_.clear();
      for (size_t i = 0; i < points.size(); ++i) {
        answers_.emplace_back(points[i], fresh[i]);
        out.push_back(FitnessOf(fresh[i]));
      }
      return out;
    }
    case Mode::kAnswer:
      for (const Eigen::VectorXd& z : points) {
        const Evaluation* e = Answer(z);
        if (!e) {
          throw std::logic_error(
              "pagmo island: the algorithm asked for a point its look-ahead did not (its "
              "generation depends on its own fitness values; it cannot be evaluated as a batch)");
        }
        out.push_back(FitnessOf(*e));
      }
      return out;
  }
  return out;
}

double PagmoEvaluations::FitnessOf(const Evaluation& e) const { return lagrangian_ ? fitness_(e) : DebFitness(e); }

void PagmoEvaluations::EndGeneration() {
  if (!lagrangian_ || answers_.empty()) return;
  const Evaluation* best = &answers_.front().second;
  for (const auto& answer : answers_) {
    if (fitness_(answer.second) < fitness_(*best)) best = &answer.second;
  }
  fitness_.Update(*best);
}

PagmoProblem::PagmoProblem(std::shared_ptr<PagmoEvaluations> evaluations, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper)
    : evaluations_(std::move(evaluations)), lower_(ToPagmo(lower)), upper_(ToPagmo(upper)) {}

pagmo::vector_double PagmoProblem::fitness(const pagmo::vector_double& x) const {
  const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  return {evaluations_->Fitness({z}).front()};
}

pagmo::vector_double PagmoProblem::batch_fitness(const pagmo::vector_double& xs) const {
  const size_t n = lower_.size();
  std::vector<Eigen::VectorXd> points;
  for (size_t i = 0; i + n <= xs.size(); i += n) {
    points.push_back(Eigen::Map<const Eigen::VectorXd>(xs.data() + i, static_cast<Eigen::Index>(n)));
  }
  return evaluations_->Fitness(points);
}

}  // namespace tstune
