// The repair policy (DESIGN §1): when a stage fails or its result is weak — a net that does
// not settle when tightened, a hoisting plan that is not safe — the repair, not the pipeline
// and not the stage, decides what to change and from which stage the net is made again. Each
// try is data (an Attempt, written to ropenet.json), and one budget bounds them all.
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ropenet/core/closed_geodesic.h"
#include "ropenet/core/mesh.h"
#include "ropenet/core/params.h"
#include "ropenet/field/cross_field.h"
#include "ropenet/hoist/plan.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/network/select_curves.h"
#include "ropenet/tighten/tighten.h"
#include "ropenet/trace/assistant_curves.h"

namespace ropenet {

/// One try of the repair loop, as written to ropenet.json's `attempts`.
struct Attempt {
  std::string stage;     ///< the stage whose failure or weak result it answers ("tighten", "hoist")
  std::string reason;    ///< what was wrong with the net it started from
  std::string proposal;  ///< what it changed
  std::string outcome;   ///< "kept: …" or "not kept: …", and why
  double seconds = 0;    ///< wall time of the stages it ran
  long long work = 0;    ///< surface queries it made (core/work_meter.h): its cost, the same on every machine
};

/// A net through the net-making stages (selection, tightening, hoist planning): what it is made
/// from, how far it got, and the repairs it carries. Plain data: the pipeline makes one per
/// try, the repair reads them.
struct NetState {
  KeyLoopsResult loops;               ///< the key loops it is made around (reinforcement loops appended)
  CrossField field;                   ///< aligned to those loops
  TraceResult curves;                 ///< traced in that field
  /// Carried from the net this one is chosen again from (SelectOptions): the relaxations and
  /// the loops its selection needed, not tried again.
  int relaxations_done = 0;
  std::vector<int> dropped_loops;
  bool shortest = false;              ///< selected as the shortest net (SelectOptions::minimize_length), not the longest
  bool cage = false;                  ///< a cage (network/cage_net.h), tightened at one tension
  std::vector<Polyline> cage_starts;  ///< the cage's loops as they start (its reinforcement loops are added)
  int cage_max_loops = 0;             ///< at most this many of them in the cage (0: as many as fit)
  std::vector<int> cage_left_out;     ///< starts whose loops may not enter (loops of a cage that did not hold)
  /// Once the cage is made: each start as settled (the first ones may come settled from the
  /// proposal), the loops in the cage and, per knot, the two loops crossing there.
  std::vector<ClosedGeodesicResult> cage_settled;
  std::vector<int> cage_chosen;
  std::vector<std::array<int, 2>> cage_knot_loops;
  std::optional<SelectResult> selection;  ///< the chosen net, untightened
  std::optional<TightenResult> tightened; ///< once tightened (written only if `unwritable` is empty)
  std::string unwritable;             ///< why the tightened net may not be written (DESIGN §6)
  std::optional<HoistResult> hoist;   ///< once planned
  std::string failure;                ///< why a stage could not make its part (NoNetError), if one could not
  int reinforcement_rounds = 0;       ///< reinforcement tries kept (paper §5.2)
  int tied_in = 0;                    ///< of those, loops tied into the net as it stood
  /// Wall time of each stage that made this net, in order (those it shares with the net it
  /// was made from included).
  std::vector<std::pair<Stage, double>> stage_seconds;
};

/// What one try changes, and so the first stage it runs again.
struct Proposal {
  enum class Kind {
    kRemakeAround,  ///< add key loops; make the net again around them (from the cross field)
    kTieIn,         ///< tie loops into the tightened net as it stands (from tightening)
    kShortest,      ///< choose the shortest net instead of the longest (from selection)
    kCage,          ///< the shortest net around the principal cross-sections alone (from the cross field)
    kPaper,         ///< the paper's net around the key loops (from the cross field): where no cage came first
  };
  Kind kind = Kind::kShortest;
  Stage answers = Stage::kTighten;    ///< the stage whose result it repairs
  std::vector<KeyLoop> add_loops;     ///< kRemakeAround, kTieIn: reinforcement loops; kCage: its loops
  bool replace_loops = false;         ///< kRemakeAround: add_loops instead of the key loops, not beside them
  std::vector<Polyline> cage_starts;  ///< kCage: the loops the cage starts from (round the whole object)
  int cage_max_loops = 0;             ///< kCage: at most this many loops in the cage (0: as many as fit)
  int cage_uncaps = -1;               ///< kCage: the try it repeats without cage_max_loops (-1: none)
  int cage_id = -1;                   ///< kCage: which of the cage's starts (its repeats keep it)
  std::vector<int> cage_left_out;     ///< kCage: starts whose loops may not enter
  std::vector<ClosedGeodesicResult> cage_settled;  ///< kCage: the starts already settled (a cage made again)
  std::string reason;                 ///< what is wrong with the current net
  std::string text;                   ///< what the try changes, for a person
  Stage first_stage() const;
};

struct NetRepairOptions {
  /// Tries in all, of every kind (--repair-budget). Each runs at least selection or tightening
  /// again; the count bounds the run's work independently of the machine. 0: no repair.
  int budget = 20;
  /// Surface queries (core/work_meter.h) of all tries together: once they have made this many,
  /// no try is begun, and the best net so far stands. It bounds a run whose tries are each
  /// long (a cage's loops settled and tightened again and again), the same on every machine.
  /// 0: no bound but `budget`.
  long long work_budget = 0;
  /// The steepest sling the rigging rules allow (CandidateOptions::max_sling_angle): a two-leg
  /// bridle's slings share the weight, W = T₁ sin θ₁ + T₂ sin θ₂, so one pulls at least
  /// W / (2 sin of this). Where that is over the rope's working load limit, no loop in the net
  /// can make a plan safe, and none is tried.
  double max_sling_angle = M_PI / 3;
};

/// The object the repairs are computed on (unit frame).
struct NetRepairScene {
  const TriMesh* surface = nullptr;
  Vec3 center_of_gravity = Vec3::Zero();
  Vec3 up = Vec3(0, 0, 1);
  double knot_size = 0;  ///< unit frame: the fallback loops are long enough to carry two knots
};

/// The repair loop's policy, one per run. `next` proposes the next try on the current net (none:
/// the net is final, good or not); `judge` says whether the try's net replaces the current one.
/// The policy (docs/method/repair.md):
/// - before any net is made (the pipeline leads with the cage, decision 062): the cage of
///   closed geodesics, kept only if it holds at one tension; where none does, the paper's net
///   around the key loops, whatever budget is left (it is the method, not a repair: its try
///   counts against neither budget);
/// - a net that does not hold at one tension (none, one that does not settle, one that would
///   slide): once, a cage of closed geodesics (network/cage_net.h), kept only if it holds;
/// - no net at all (a stage could not make its part from these key loops: the selection
///   infeasible, no room for a cap, two loops touching): once, the net made again around the
///   fallback loops alone (cross-sections around the principal axes), kept if it gives a net;
/// - a cage of three loops or more that does not hold: made again without the loop through the
///   most knots that did not settle or would slide (ties: the least straight), while two remain;
/// - a written net that would slide at one tension: once, the shortest net instead of the
///   longest (the fewest assistant curves: more of its knots are straight crossings of key
///   loops), kept only if it holds at one tension;
/// - a plan that is not safe, on a net that holds at one tension, where the steepest two slings
///   would pull under the rope's working load limit: reinforcement loops (paper §5.2) through the overloaded edges
///   at half, a third and two thirds of their length — or, where no anchor pair holds the net,
///   one loop over the top — each made into the net again and tied into the net as it stands,
///   in the order likelier to help; kept only if its plan is better.
class NetRepair {
 public:
  NetRepair(const NetRepairScene& scene, const NetRepairOptions& options);

  /// The next try on `current`, or none.
  std::optional<Proposal> next(const NetState& current, std::vector<std::string>* notes = nullptr);
  /// Whether `tried` (made from `current` by `proposal`) replaces it; records the attempt.
  /// `work`: the surface queries the try made (core/work_meter.h).
  bool judge(const NetState& current, const NetState& tried, const Proposal& proposal, double seconds,
             long long work = 0);

  const std::vector<Attempt>& attempts() const { return attempts_; }
  /// The tries queued behind the one just proposed.
  int tries_queued() const { return static_cast<int>(queue_.size()); }
  /// Budget left (tries; the paper's net is not a repair try).
  int tries_left() const { return options_.budget - (static_cast<int>(attempts_.size()) - paper_tries_); }
  /// Surface queries the repair tries have made so far (the paper's net's not counted).
  long long work_spent() const;
  /// Whether the tries stopped because `work_budget` was spent.
  bool work_budget_ended() const { return work_budget_ended_; }

 private:
  void propose_reinforcement(const NetState& current, std::vector<std::string>* notes);
  bool slings_can_carry(const HoistPlan& plan, std::vector<std::string>* notes) const;
  bool cage_search_goes_on(const NetState& kept) const;
  void drop_uncapped(int cage_id);
  void propose_sections(const NetState& current);
  void propose_shortest(const NetState& current);
  void propose_cage(const NetState& current);
  std::vector<Polyline> with_knot_room(std::vector<Polyline> starts) const;
  void propose_cage_without_a_loop(const NetState& tried, const Proposal& cage);
  std::optional<Proposal> first_net(const NetState& current);

  NetRepairScene scene_;
  NetRepairOptions options_;
  std::vector<Attempt> attempts_;
  std::deque<Proposal> queue_;          ///< the tries left for the current net's trouble
  std::deque<Proposal> later_cages_;    ///< cage starts left once a cage held: after its reinforcement
  bool exhausted_ = false;              ///< nothing more to try on the current net
  bool work_budget_ended_ = false;
  int reinforce_step_ = 0;              ///< next point along the overloaded edges (0: midpoints)
  bool sections_tried_ = false;         ///< the net was made around the fallback loops once
  bool shortest_tried_ = false;         ///< the shortest net was tried once
  bool cage_tried_ = false;             ///< the cage of cross-sections was tried once
  int paper_tries_ = 0;                 ///< attempts that made the paper's net (not repair tries)
  long long paper_work_ = 0;            ///< the surface queries those made
};

/// Whether no net was made yet: no selection, no tightening, no stage's failure (the pipeline
/// leads with the cage from such a state).
bool nothing_made(const NetState& s);

/// Whether a net's plan is better than another's: safe, or holding where the other does not,
/// or holding with a smaller maximum stress.
bool plans_better(const HoistResult& next, const HoistResult& before);

}  // namespace ropenet
