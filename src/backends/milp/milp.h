// A small mixed-integer linear program and its solution, behind which GLPK sits (glpk.cpp is
// the only file that includes GLPK). Every model is checked before it is handed over, and
// GLPK's error hook is installed, so a bad model is an error, never an abort().
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ropenet::milp {

struct Variable {
  double lower = 0, upper = 1;
  double objective = 0;
  bool integer = true;
  std::string name;  ///< for messages
};

struct Row {
  std::vector<std::pair<int, double>> terms;  ///< (variable, coefficient)
  double lower = -1e300, upper = 1e300;      ///< ±1e300 = unbounded
  std::string name;
};

struct Problem {
  std::vector<Variable> variables;
  std::vector<Row> rows;
  bool maximize = true;
  /// Branch-and-bound subproblems GLPK may create before it stops with its incumbent: the
  /// search limit that keeps results the same on any machine.
  long node_limit = 20000;
  /// Simplex iterations GLPK may make in all (0: none) before it stops with its incumbent: the
  /// work of a search whose nodes are dear (a large program), counted the same on any machine.
  long iteration_limit = 0;
  /// A guard against a hang only, set well above what node_limit takes: a clock makes the
  /// result depend on the machine.
  double time_limit_s = 600;
  double relative_gap = 1e-4;

  int add_variable(Variable v) {
    variables.push_back(std::move(v));
    return static_cast<int>(variables.size()) - 1;
  }
  void add_row(Row r) { rows.push_back(std::move(r)); }
};

enum class Status { kOptimal, kFeasible, kInfeasible, kNoSolution, kError };
const char* status_name(Status s);

struct Solution {
  Status status = Status::kError;
  std::vector<double> x;
  double objective = 0;
  double gap = 0;       ///< relative gap of the incumbent when a limit stopped the search
  std::string limit;    ///< "node limit", "iteration limit" or "time limit" when one stopped the search
  long nodes = 0;       ///< branch-and-bound subproblems created
  long iterations = 0;  ///< simplex iterations made
  double seconds = 0;
  std::string message;  ///< why, for kError / kInfeasible
};

/// Checks the model (indices, finite numbers, bounds) and throws std::invalid_argument with
/// the first problem found.
void check(const Problem& p);
/// Solves with GLPK's branch-and-cut (presolver on). Never aborts the process.
Solution solve(const Problem& p);

}  // namespace ropenet::milp
