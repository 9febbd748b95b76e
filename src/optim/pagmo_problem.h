// The project's Problem as a pagmo2 user-defined problem: one objective, DebFitness
// (constraints folded in by Deb's rules) or a LagrangianFitness, over the problem's box. Both fitness and
// batch_fitness go through a PagmoEvaluations, which keys every evaluation in the history
// and evaluates a whole batch through Problem::EvaluateBatch at once (in parallel now,
// across MPI ranks later).
//
// pagmo 2.18's CMA-ES and SADE ask for one fitness at a time, though the points of a
// generation do not depend on each other's fitness. So each generation is evolved twice:
// first a copy of the algorithm evolves with the evaluations in look-ahead mode, which
// only collects the points asked for (answering 0); the island evaluates them as one
// batch; then the algorithm itself evolves in answer mode and gets every fitness from
// that batch. An asked point missing from the batch (an algorithm whose generation
// depends on its own fitness values) is an error, never a silent extra evaluation.
#pragma once

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <pagmo/types.hpp>

#include "optim/lagrangian_fitness.h"
#include "tstune/optim/problem.h"

namespace tstune {

class PagmoEvaluations {
 public:
  // evaluate: the island's keyed batch evaluation (history and budget are the island's).
  using BatchFunction = std::function<std::vector<Evaluation>(const std::vector<Eigen::VectorXd>&)>;
  // lagrangian: rank by an augmented Lagrangian (else by Deb's rules).
  PagmoEvaluations(BatchFunction evaluate, bool lagrangian, int constraints)
      : evaluate_(std::move(evaluate)), lagrangian_(lagrangian), fitness_(constraints) {}

  // Look-ahead: collect the points asked for, answer 0.
  void BeginLookAhead() {
    mode_ = Mode::kLookAhead;
    asked_.clear();
  }
  const std::vector<Eigen::VectorXd>& asked() const { return asked_; }
  // Evaluate: every batch asked for is evaluated and becomes the answers.
  void BeginEvaluating() { mode_ = Mode::kEvaluate; }
  // Answer: every point asked for must be among the answers (std::logic_error if not).
  void BeginAnswering() { mode_ = Mode::kAnswer; }

  // The fitness of each point (look-ahead: 0).
  std::vector<double> Fitness(const std::vector<Eigen::VectorXd>& points);
  // After a generation: the augmented Lagrangian follows the answers' best point (Deb: nothing).
  void EndGeneration();

 private:
  enum class Mode { kLookAhead, kEvaluate, kAnswer };
  const Evaluation* Answer(const Eigen::VectorXd& z) const;
  double FitnessOf(const Evaluation& e) const;

  BatchFunction evaluate_;
  Mode mode_ = Mode::kEvaluate;
  bool lagrangian_;
  LagrangianFitness fitness_;
  std::vector<Eigen::VectorXd> asked_;
  std::vector<std::pair<Eigen::VectorXd, Evaluation>> answers_;
};

class PagmoProblem {
 public:
  PagmoProblem() = default;  // pagmo requires it; unusable
  PagmoProblem(std::shared_ptr<PagmoEvaluations> evaluations, const Eigen::VectorXd& lower,
               const Eigen::VectorXd& upper);

  pagmo::vector_double fitness(const pagmo::vector_double& x) const;
  // xs: the points one after another (pagmo's batch layout); one fitness each.
  pagmo::vector_double batch_fitness(const pagmo::vector_double& xs) const;
  bool has_batch_fitness() const { return true; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower_, upper_}; }

 private:
  std::shared_ptr<PagmoEvaluations> evaluations_;
  pagmo::vector_double lower_, upper_;
};

}  // namespace tstune
