#pragma once
// Private to the estimator: what a result keeps of a Ceres solve (status.h),
// shared by the joint estimator and the target fusion.
#include <ceres/solver.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "geoloc/estimator/status.h"

namespace geoloc::estimator::internal {

inline SolverTermination TerminationOf(const ceres::Solver::Summary& summary) {
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
      return SolverTermination::kConvergence;
    case ceres::NO_CONVERGENCE:
      return SolverTermination::kNoConvergence;
    case ceres::FAILURE:
      return SolverTermination::kFailure;
    case ceres::USER_SUCCESS:
      return SolverTermination::kUserSuccess;
    case ceres::USER_FAILURE:
      return SolverTermination::kUserFailure;
  }
  return SolverTermination::kFailure;
}

// Iterations the minimizer took. Ceres' summary.iterations[0] is the
// starting point, not a step, so a solve capped at max_num_iterations = n
// holds n + 1 entries and reports n here.
inline int IterationsOf(const ceres::Solver::Summary& summary) {
  return std::max(0, static_cast<int>(summary.iterations.size()) - 1);
}

// The message of a solve stopped by max_solver_iterations (Status::
// kIterationLimit): `who` names the estimator, `result` what it returns.
inline std::string IterationLimitMessage(const std::string& who, int max_solver_iterations,
                                         int weight_updates, double final_cost,
                                         const std::string& result) {
  std::ostringstream m;
  m << who << ": Ceres stopped at max_solver_iterations = " << max_solver_iterations
    << " in the last of " << weight_updates << " solve(s) before a tolerance was met (cost "
    << final_cost << "); the " << result << " is where it stopped, not the optimum";
  return m.str();
}

}  // namespace geoloc::estimator::internal
