// GLPK behind milp::solve. GLPK calls abort() after its error hook returns, so the hook jumps
// back to solve() instead (the documented way), which then frees GLPK's environment.
#include <glpk.h>

#include <chrono>
#include <cmath>
#include <csetjmp>
#include <mutex>
#include <stdexcept>

#include "backends/milp/milp.h"

namespace ropenet::milp {
namespace {

std::jmp_buf g_jump;       // where GLPK's error hook returns to
std::mutex g_glpk_lock;    // GLPK's environment is per thread but its hook is global: one at a time

void on_glpk_error(void*) { std::longjmp(g_jump, 1); }

struct SearchProbe {
  double gap = 0;
  long node_limit = 0;
  long iteration_limit = 0;  // 0: none
  long nodes = 0;       // subproblems created so far
  bool stopped = false; // the node budget ended the search
  bool out_of_iterations = false;  // the iteration budget did
};

// Records the gap and stops the search once it has created node_limit subproblems: a count,
// unlike GLPK's clock, gives the same answer on a slow or busy machine.
void callback(glp_tree* tree, void* info) {
  auto* probe = static_cast<SearchProbe*>(info);
  if (glp_ios_reason(tree) == GLP_IBINGO || glp_ios_reason(tree) == GLP_ISELECT) {
    const double g = glp_ios_mip_gap(tree);
    if (std::isfinite(g)) probe->gap = g;
  }
  if (glp_ios_reason(tree) == GLP_ISELECT) {
    int active = 0, current = 0, total = 0;
    glp_ios_tree_size(tree, &active, &current, &total);
    probe->nodes = total;
    if (total >= probe->node_limit) {
      probe->stopped = true;
      glp_ios_terminate(tree);
    } else if (probe->iteration_limit > 0 && glp_get_it_cnt(glp_ios_get_prob(tree)) >= probe->iteration_limit) {
      probe->out_of_iterations = true;
      glp_ios_terminate(tree);
    }
  }
}

int bound_type(double lo, double hi) {
  const bool has_lo = lo > -1e299, has_hi = hi < 1e299;
  if (has_lo && has_hi) return lo == hi ? GLP_FX : GLP_DB;
  if (has_lo) return GLP_LO;
  if (has_hi) return GLP_UP;
  return GLP_FR;
}

}  // namespace

const char* status_name(Status s) {
  switch (s) {
    case Status::kOptimal: return "optimal";
    case Status::kFeasible: return "feasible (search limit)";
    case Status::kInfeasible: return "infeasible";
    case Status::kNoSolution: return "no solution found within the search limit";
    case Status::kError: return "error";
  }
  return "error";
}

void check(const Problem& p) {
  const int n = static_cast<int>(p.variables.size());
  if (n == 0) throw std::invalid_argument("MILP has no variables");
  for (int j = 0; j < n; ++j) {
    const Variable& v = p.variables[j];
    if (!std::isfinite(v.objective)) throw std::invalid_argument("variable " + v.name + ": objective not finite");
    if (std::isnan(v.lower) || std::isnan(v.upper) || v.lower > v.upper)
      throw std::invalid_argument("variable " + v.name + ": bad bounds");
  }
  for (const Row& r : p.rows) {
    if (std::isnan(r.lower) || std::isnan(r.upper) || r.lower > r.upper)
      throw std::invalid_argument("row " + r.name + ": bad bounds");
    std::vector<char> seen(n, 0);
    for (const auto& [j, a] : r.terms) {
      if (j < 0 || j >= n) throw std::invalid_argument("row " + r.name + ": variable index out of range");
      if (!std::isfinite(a)) throw std::invalid_argument("row " + r.name + ": coefficient not finite");
      if (seen[j]) throw std::invalid_argument("row " + r.name + ": variable listed twice");
      seen[j] = 1;
    }
  }
  if (!(p.time_limit_s > 0)) throw std::invalid_argument("MILP time limit must be positive");
  if (p.node_limit < 1) throw std::invalid_argument("MILP node limit must be at least 1");
}

Solution solve(const Problem& p) {
  check(p);
  const std::lock_guard<std::mutex> guard(g_glpk_lock);
  const auto start = std::chrono::steady_clock::now();
  Solution sol;
  const int n = static_cast<int>(p.variables.size()), m = static_cast<int>(p.rows.size());
  // Everything with a destructor is built before setjmp: a jump back must not skip one.
  std::vector<int> ia = {0}, ja = {0};
  std::vector<double> ar = {0};
  for (int i = 0; i < m; ++i)
    for (const auto& [j, a] : p.rows[i].terms) {
      ia.push_back(i + 1);
      ja.push_back(j + 1);
      ar.push_back(a);
    }
  sol.x.resize(n);
  SearchProbe probe;
  probe.node_limit = p.node_limit;
  probe.iteration_limit = p.iteration_limit;
  glp_prob* lp = nullptr;
  glp_term_out(GLP_OFF);
  glp_error_hook(on_glpk_error, nullptr);
  if (setjmp(g_jump)) {
    // GLPK failed inside: its environment is unusable, free it and report.
    glp_free_env();
    sol.status = Status::kError;
    sol.message = "GLPK reported an internal error";
    sol.x.clear();
    return sol;
  }
  lp = glp_create_prob();
  glp_set_obj_dir(lp, p.maximize ? GLP_MAX : GLP_MIN);
  glp_add_cols(lp, n);
  for (int j = 0; j < n; ++j) {
    const Variable& v = p.variables[j];
    glp_set_col_bnds(lp, j + 1, bound_type(v.lower, v.upper), v.lower, v.upper);
    glp_set_obj_coef(lp, j + 1, v.objective);
    if (v.integer) glp_set_col_kind(lp, j + 1, (v.lower == 0 && v.upper == 1) ? GLP_BV : GLP_IV);
  }
  if (m > 0) glp_add_rows(lp, m);
  for (int i = 0; i < m; ++i)
    glp_set_row_bnds(lp, i + 1, bound_type(p.rows[i].lower, p.rows[i].upper), p.rows[i].lower, p.rows[i].upper);
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());

  glp_iocp parm;
  glp_init_iocp(&parm);
  parm.presolve = GLP_ON;
  parm.tm_lim = static_cast<int>(std::min(p.time_limit_s * 1000.0, 2e9));
  parm.mip_gap = p.relative_gap;
  parm.msg_lev = GLP_MSG_OFF;
  parm.fp_heur = GLP_ON;
  parm.cb_func = callback;
  parm.cb_info = &probe;
  const int rc = glp_intopt(lp, &parm);
  const int status = glp_mip_status(lp);
  if (status == GLP_OPT || status == GLP_FEAS) {
    // GLP_EMIPGAP: the incumbent is within relative_gap of the bound, optimal as asked.
    const bool optimal = (rc == 0 && status == GLP_OPT) || rc == GLP_EMIPGAP;
    sol.status = optimal ? Status::kOptimal : Status::kFeasible;
    sol.objective = glp_mip_obj_val(lp);
    for (int j = 0; j < n; ++j) sol.x[j] = glp_mip_col_val(lp, j + 1);
    sol.gap = status == GLP_OPT ? 0.0 : probe.gap;
    if (sol.status == Status::kFeasible)
      sol.limit = probe.stopped ? "node limit" : probe.out_of_iterations ? "iteration limit" : "time limit";
  } else if (status == GLP_NOFEAS || rc == GLP_ENOPFS) {
    sol.status = Status::kInfeasible;
    sol.message = "no integer solution satisfies the constraints";
  } else if (rc == GLP_ESTOP || rc == GLP_ETMLIM) {
    sol.status = Status::kNoSolution;
    sol.message = rc != GLP_ESTOP           ? "time limit reached before any integer solution"
                  : probe.out_of_iterations ? "iteration limit reached before any integer solution"
                                            : "node limit reached before any integer solution";
  } else {
    sol.status = Status::kError;
    sol.message = "glp_intopt returned " + std::to_string(rc);
  }
  sol.iterations = glp_get_it_cnt(lp);
  glp_delete_prob(lp);
  glp_error_hook(nullptr, nullptr);
  sol.nodes = probe.nodes;
  sol.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sol;
}

}  // namespace ropenet::milp
