// A pagmo2 island: a population algorithm evolved one generation at a time, each
// generation evaluated as one batch (the look-ahead of pagmo_problem.h), within the
// island's budget exactly: a generation that does not fit is evaluated as far as the
// budget goes and the island ends. CMA-ES with restarts (IPOP) starts again from a fresh
// random population of twice the size when it converges or stagnates.
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/deb_fitness.h"
#include "optim/island.h"
#include "optim/pagmo_problem.h"

namespace tstune {
namespace {

// Smaller populations than this are not evolved (pagmo's CMA-ES needs 5, SADE 7): what
// is left of the budget goes to random points.
constexpr long kMinimumPopulation = 8;
// Stagnation (restarts only): the best fitness improved by less than this fraction over
// Hansen's TolHistFun window of 10 + 30 n / lambda generations.
constexpr double kStagnationImprovement = 1e-4;

unsigned PagmoSeed(std::uint64_t seed, int island, int restart) {
  const std::uint64_t mixed = seed * 1000003ULL + static_cast<std::uint64_t>(island) * 7919ULL +
                              static_cast<std::uint64_t>(restart) * 104729ULL;
  return static_cast<unsigned>(mixed ^ (mixed >> 32));
}

pagmo::algorithm MakeAlgorithm(const GlobalAlgorithm& a, unsigned seed) {
  switch (a.pagmo) {
    case PagmoAlgorithm::kCmaes:
      // One generation an evolve, state kept between them (memory), never outside the box.
      return pagmo::algorithm(pagmo::cmaes(1, -1, -1, -1, -1, a.step, 1e-9, 1e-9, /*memory=*/true,
                                           /*force_bounds=*/true, seed));
    case PagmoAlgorithm::kSade: return pagmo::algorithm(pagmo::sade(1, 2, 1, 1e-9, 1e-9, /*memory=*/true, seed));
    case PagmoAlgorithm::kNone: break;
  }
  throw std::invalid_argument(std::string("pagmo island: ") + a.name + " is not a pagmo algorithm");
}

pagmo::vector_double Flatten(const std::vector<Eigen::VectorXd>& points) {
  pagmo::vector_double flat;
  for (const Eigen::VectorXd& z : points) flat.insert(flat.end(), z.data(), z.data() + z.size());
  return flat;
}

struct PagmoIsland {
  const GlobalAlgorithm& algorithm;
  const Problem& problem;
  Island* island;
  Eigen::VectorXd lo, hi;
  std::shared_ptr<PagmoEvaluations> evaluations;
  pagmo::problem udp;

  PagmoIsland(const GlobalAlgorithm& a, const Problem& p, Island* s)
      : algorithm(a),
        problem(p),
        island(s),
        lo(p.LowerBounds()),
        hi(p.UpperBounds()),
        evaluations(std::make_shared<PagmoEvaluations>(
            [this](const std::vector<Eigen::VectorXd>& points) { return EvaluateKeyed(points); }, a.lagrangian,
            p.num_constraints())),
        udp(PagmoProblem(evaluations, lo, hi)) {}

  // The island's evaluations, keyed global/<island>/<count>, offered to its best in order.
  std::vector<Evaluation> EvaluateKeyed(const std::vector<Eigen::VectorXd>& points) {
    if (island->count + static_cast<long>(points.size()) > island->budget) {
      throw std::logic_error("pagmo island: a batch past the island's budget");
    }
    std::vector<Evaluation> out =
        island->evaluator->Run(island->stage, island->index, island->count, points, island->threads, island->summary);
    island->count += static_cast<long>(points.size());
    for (size_t p = 0; p < points.size(); ++p) island->best.Offer(points[p], out[p]);
    return out;
  }

  // Evaluates points as one batch through the pagmo problem's batch_fitness.
  pagmo::vector_double EvaluateBatch(const pagmo::problem& on, const std::vector<Eigen::VectorXd>& points) {
    evaluations->BeginEvaluating();
    return pagmo::member_bfe{}(on, Flatten(points));
  }

  // Seeded uniform points in the box; island 0's first population starts with the
  // problem's start point.
  std::vector<Eigen::VectorXd> RandomPoints(long count, int restart) const {
    std::mt19937_64 rng(PagmoSeed(island->seed, island->index, restart));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::VectorXd> points;
    if (island->index == 0 && restart == 0 && count > 0) points.push_back(problem.StartPoint());
    while (static_cast<long>(points.size()) < count) {
      Eigen::VectorXd z(lo.size());
      for (int i = 0; i < z.size(); ++i) z[i] = lo[i] + (hi[i] - lo[i]) * unit(rng);
      points.push_back(z);
    }
    return points;
  }

  // A population of `size` seeded points, evaluated as one batch.
  pagmo::population InitialPopulation(long size, int restart) {
    pagmo::population pop(udp, 0u, PagmoSeed(island->seed, island->index, restart));
    const std::vector<Eigen::VectorXd> points = RandomPoints(size, restart);
    const pagmo::vector_double fitness = EvaluateBatch(pop.get_problem(), points);
    for (size_t p = 0; p < points.size(); ++p) {
      pop.push_back(pagmo::vector_double(points[p].data(), points[p].data() + points[p].size()), {fitness[p]});
    }
    return pop;
  }

  void CheckInsideTheBox(const std::vector<Eigen::VectorXd>& points) const {
    for (const Eigen::VectorXd& z : points) {
      if ((z.array() < lo.array()).any() || (z.array() > hi.array()).any()) {
        throw std::logic_error(std::string("pagmo island: ") + algorithm.name + " asked for a point outside the box");
      }
    }
  }

  void Run() {
    // CMA-ES's default population for n coordinates: 4 + floor(3 ln n).
    long population = algorithm.population > 0
                          ? algorithm.population
                          : 4 + static_cast<long>(std::floor(3.0 * std::log(static_cast<double>(lo.size()))));
    population = std::max(population, kMinimumPopulation);
    int restart = 0;
    while (true) {
      const long window = 10 + (30 * lo.size()) / population;
      const long left = island->budget - island->count;
      if (left < std::min(population, kMinimumPopulation)) {
        // Too little for a population: the rest on seeded random points.
        if (left > 0) EvaluateBatch(udp, RandomPoints(left, restart + 1000));
        island->termination.reason = Termination::Reason::kBudgetReached;
        return;
      }
      pagmo::population pop = InitialPopulation(std::min(population, left), restart);
      pagmo::algorithm evolver = MakeAlgorithm(algorithm, PagmoSeed(island->seed, island->index, restart));
      double best = std::numeric_limits<double>::infinity();
      long since_progress = 0;
      bool restart_now = false;
      while (!restart_now) {
        if (island->StopRequested()) return;
        const long remaining = island->budget - island->count;
        if (remaining <= 0) {
          island->termination.reason = Termination::Reason::kBudgetReached;
          return;
        }
        evaluations->BeginLookAhead();
        {
          pagmo::algorithm probe = evolver;
          probe.evolve(pop);
        }
        std::vector<Eigen::VectorXd> asked = evaluations->asked();
        if (asked.empty()) {  // converged: the algorithm stopped before asking
          if (!algorithm.restarts) {
            island->termination.reason = Termination::Reason::kConverged;
            return;
          }
          restart_now = true;
          break;
        }
        CheckInsideTheBox(asked);
        if (static_cast<long>(asked.size()) >= remaining) {
          // The last generation: as far as the budget goes.
          asked.resize(static_cast<size_t>(remaining));
          EvaluateBatch(pop.get_problem(), asked);
          island->termination.reason = Termination::Reason::kBudgetReached;
          return;
        }
        EvaluateBatch(pop.get_problem(), asked);
        evaluations->BeginAnswering();
        pop = evolver.evolve(pop);
        evaluations->EndGeneration();
        const double generation_best = pop.get_f()[pop.best_idx()][0];
        if (generation_best < best - kStagnationImprovement * std::max(std::abs(best), 1e-12) || !std::isfinite(best)) {
          since_progress = 0;
        } else {
          ++since_progress;
        }
        best = std::min(best, generation_best);
        restart_now = algorithm.restarts && since_progress >= window;
      }
      ++restart;
      population *= 2;  // IPOP
    }
  }
};

}  // namespace

void RunPagmoIsland(const GlobalAlgorithm& algorithm, const Problem& problem, Island* island) {
  PagmoIsland(algorithm, problem, island).Run();
}

}  // namespace tstune
