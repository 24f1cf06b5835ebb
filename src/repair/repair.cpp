// The repair policy: what to change when a net does not settle or its plan is not safe
// (docs/method/repair.md).
#include "ropenet/repair/repair.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/polyline.h"
#include "ropenet/hoist/reinforcement_loops.h"

namespace ropenet {
namespace {

std::string shortened(double x, int chars) { return std::to_string(x).substr(0, chars); }

bool none_held(const HoistResult& h) { return h.stats.feasible_pairs == 0; }

bool holds_at_one_tension(const NetState& s) {
  return s.tightened && s.unwritable.empty() && s.tightened->stats.holds_at_one_tension;
}

// The points at fraction `at` of their length of the edges over the working load limit in the plan.
std::vector<Vec3> overloaded_points(const RopeGraph& net, const HoistPlan& plan, double at) {
  std::vector<Vec3> points;
  for (size_t e = 0; e < plan.edge_tension_n.size() && e < net.edges.size(); ++e)
    if (std::max(plan.edge_tension_n[e][0], plan.edge_tension_n[e][1]) > plan.material.working_load_limit_n) {
      const Polyline& line = net.edges[e].polyline;
      points.push_back(point_at_arc_length(line, at * polyline_length(line)));
    }
  return points;
}

// Where a try's net stands, for its outcome.
std::string net_outcome(const NetState& s) {
  if (!s.failure.empty()) return s.failure;
  if (!s.unwritable.empty()) return s.unwritable;
  std::string net = "tightened";
  if (s.tightened) {
    const TightenStats& st = s.tightened->stats;
    net = std::to_string(s.tightened->graph.num_nodes()) + " knots, " +
          (st.holds_at_one_tension ? std::string("holds at one tension")
                                   : "slides at one tension (" + std::to_string(st.sliding_knots) + " knots, worst " +
                                         shortened(st.max_one_tension_friction_held, 5) + ")");
  }
  if (!s.hoist) return net;
  if (s.hoist->plan.valid) return net + "; safe plan, max load " + shortened(s.hoist->stats.max_load_ratio, 5) + " of the limit";
  if (none_held(*s.hoist)) return net + "; no anchor pair holds its net";
  return net + "; max load " + shortened(s.hoist->stats.max_load_ratio, 5) + " of the limit";
}

const double kAlongOverloadedEdge[] = {0.5, 1.0 / 3, 2.0 / 3};

// Loops in a cage's first tries: a parcel's three ribbons, each pair crossing twice.
constexpr int kParcelLoops = 3;

}  // namespace

Stage Proposal::first_stage() const {
  switch (kind) {
    case Kind::kRemakeAround: return Stage::kField;
    case Kind::kTieIn: return Stage::kTighten;
    case Kind::kShortest: return Stage::kSelect;
    case Kind::kCage: return Stage::kField;
    case Kind::kPaper: return Stage::kField;
  }
  return Stage::kSelect;
}

bool plans_better(const HoistResult& next, const HoistResult& before) {
  return next.plan.valid ||
         (next.stats.feasible_pairs > 0 &&
          (none_held(before) || next.plan.max_tension_n < before.plan.max_tension_n));
}

NetRepair::NetRepair(const NetRepairScene& scene, const NetRepairOptions& options) : scene_(scene), options_(options) {}

long long NetRepair::work_spent() const {
  long long spent = 0;
  for (const Attempt& a : attempts_) spent += a.work;
  return spent - paper_work_;
}

bool nothing_made(const NetState& s) { return !s.selection && !s.tightened && s.failure.empty(); }

// Before any net (decision 062): a net tied from one rope and pulled tight carries one tension,
// and a knot balances frictionlessly at one tension only where its four ropes are two straight
// strands crossing; the cage's are, by construction. So the cage first, while budget is left;
// where none holds, the paper's net around the key loops (§4), whatever is left — the run
// always ends with a net or the reason there is none.
std::optional<Proposal> NetRepair::first_net(const NetState& current) {
  if (!cage_tried_) {
    cage_tried_ = true;
    propose_cage(current);
  }
  const bool budget_left =
      tries_left() > 0 && !work_budget_ended_ && (options_.work_budget <= 0 || work_spent() < options_.work_budget);
  if (!queue_.empty() && budget_left) {
    Proposal p = std::move(queue_.front());
    queue_.pop_front();
    return p;
  }
  queue_.clear();
  Proposal p;
  p.kind = Proposal::Kind::kPaper;
  p.answers = Stage::kSelect;
  p.reason = attempts_.empty() ? "no cage of loops could be made on this object" : "no cage held at one tension";
  p.text = "make the paper's net: assistant curves along the cross field of the key loops, selected as the longest";
  return p;
}

std::optional<Proposal> NetRepair::next(const NetState& current, std::vector<std::string>* notes) {
  if (nothing_made(current)) return paper_tries_ == 0 ? first_net(current) : std::nullopt;
  if (tries_left() <= 0 || work_budget_ended_) return std::nullopt;
  // Where there is no net to write, first, once: a net of straight strands, which needs nothing
  // of the nets that failed but the object.
  const bool written = current.tightened && current.unwritable.empty() && current.failure.empty();
  if (queue_.empty() && !cage_tried_ && !written && (current.tightened || !current.failure.empty())) {
    cage_tried_ = true;
    propose_cage(current);
  }
  if (queue_.empty() && !exhausted_) {
    // The reinforcements step by step along the overloaded edges, the next step only once the
    // tries of the one before were not kept; only on a net that holds at one tension, as a net
    // that would slide is not safe to lift whatever its plan.
    if (!current.failure.empty() && !current.tightened && !sections_tried_) {
      propose_sections(current);
      sections_tried_ = true;
    } else if (current.tightened && current.unwritable.empty() && !holds_at_one_tension(current) &&
               !current.shortest && !shortest_tried_) {
      propose_shortest(current);
      shortest_tried_ = true;
    } else if (written && !holds_at_one_tension(current) && !cage_tried_) {  // then the cage, once
      propose_cage(current);
      cage_tried_ = true;
    } else if (current.hoist && !current.hoist->plan.valid && holds_at_one_tension(current) &&
               slings_can_carry(current.hoist->plan, notes)) {
      propose_reinforcement(current, notes);
      exhausted_ = reinforce_step_ >= 3;
    } else {
      exhausted_ = true;
    }
  }
  // The kept cage's plan is still not safe once reinforced: the other cage starts (decision 063).
  if (queue_.empty() && exhausted_ && !later_cages_.empty() && current.hoist && !current.hoist->plan.valid) {
    queue_.swap(later_cages_);  // the queue was empty: so is later_cages_ now
  }
  if (queue_.empty()) return std::nullopt;
  if (options_.work_budget > 0 && work_spent() >= options_.work_budget) {  // a try is due, but no work is left
    if (notes)
      notes->push_back("repair: the work budget ended (" + std::to_string(work_spent()) + " surface queries in " +
                       std::to_string(attempts_.size()) + " tries): the best net so far stands");
    work_budget_ended_ = true;
    return std::nullopt;
  }
  Proposal p = std::move(queue_.front());
  queue_.pop_front();
  return p;
}

// Whether a two-leg bridle of this rope can carry the weight at all: if even the steepest slings
// pull over the working load limit, reinforcing the net cannot make a plan safe (a thicker rope
// can: the plan names it).
bool NetRepair::slings_can_carry(const HoistPlan& plan, std::vector<std::string>* notes) const {
  const double least = least_sling_tension(plan, options_.max_sling_angle);
  if (least <= plan.material.working_load_limit_n) return true;
  if (notes)
    notes->push_back("reinforcement: none tried: each of two slings pulls at least " + shortened(least, 7) +
                     " N, over the rope's working load limit of " + shortened(plan.material.working_load_limit_n, 7) +
                     " N, whatever the net");
  return false;
}

// The cap on a cage's loops cut this start's cage short only where the cage reached it: where it
// did not, the same starts without the cap make the same cage, and that try is dropped.
void NetRepair::drop_uncapped(int cage_id) {
  for (std::deque<Proposal>* q : {&queue_, &later_cages_})
    q->erase(std::remove_if(q->begin(), q->end(), [&](const Proposal& p) { return p.cage_uncaps == cage_id; }),
             q->end());
}

// A cage that holds at one tension but has no safe plan does not end the cage's starts where a
// two-leg bridle of this rope could carry the weight: another start's cage may carry rope where
// slings reach, or share the load better (decision 063). The best plan of the cages that hold
// stands; where the rope is too weak whatever the net, the first that holds does.
bool NetRepair::cage_search_goes_on(const NetState& kept) const {
  return kept.hoist && !kept.hoist->plan.valid && slings_can_carry(kept.hoist->plan, nullptr);
}

// Paper §5.2, loop reinforcement: closed field-aligned loops through the overloaded edges (at
// their midpoints, else at a third or two thirds of their length, where a loop beside the
// midpoint may tie in where the midpoint's would put a knot too close to one of the net's). Where
// no pair holds the net (so none is overloaded: the net lacks anchors — all on one side of the
// plumb line, or none where the slings reach), one loop where the plumb line enters the object
// from above, which crosses the plumb line's vertical planes on both sides. Each loop set is
// tried two ways: the paper's (the net made again around it) and tied into the net as it stands;
// where no pair holds, the tie-in first (the net lacks anchors, not strength, and the net made
// again is another net).
void NetRepair::propose_reinforcement(const NetState& current, std::vector<std::string>* notes) {
  const HoistResult& hoist = *current.hoist;
  const RopeGraph& net = current.tightened->graph;
  const bool unheld = none_held(hoist);
  const auto note = [&](const std::string& text) {
    if (notes) notes->push_back(text);
  };
  while (reinforce_step_ < 3) {
    const double at = kAlongOverloadedEdge[reinforce_step_++];
    std::vector<Vec3> through = overloaded_points(net, hoist.plan, at);
    std::string reason = std::to_string(through.size()) + " edge(s) over the limit";
    if (through.empty() && unheld)
      if (const std::optional<Vec3> top = top_on_plumb_line(*scene_.surface, scene_.center_of_gravity, scene_.up)) {
        through.push_back(*top);
        reason = "no anchor pair holds the net";
        note("reinforcement: no anchor pair holds the net: a loop over the top of the object");
      }
    if (through.empty()) {
      note(unheld ? "reinforcement: no anchor pair holds the net and the plumb line misses the object: nothing to reinforce"
                  : "reinforcement: no edge is over the limit: nothing to reinforce");
      reinforce_step_ = 3;
      return;
    }
    const ReinforcementLoops added = reinforcement_loops(*scene_.surface, current.field, current.loops.loops, through);
    for (const std::string& n : added.notes) note(n);
    if (unheld) reinforce_step_ = 3;  // the top is one point: nothing along edges to move to
    if (added.loops.empty()) continue;
    const std::string where = unheld ? "over the top" : at == 0.5 ? "through the overloaded edges' midpoints"
                              : at < 0.5 ? "through the overloaded edges at a third of their length"
                                         : "through the overloaded edges at two thirds of their length";
    for (const bool tie : unheld ? std::array<bool, 2>{true, false} : std::array<bool, 2>{false, true}) {
      Proposal p;
      p.kind = tie ? Proposal::Kind::kTieIn : Proposal::Kind::kRemakeAround;
      p.answers = Stage::kHoist;
      p.add_loops = added.loops;
      p.reason = reason;
      p.text = std::to_string(added.loops.size()) + " reinforcement loop(s) " + where +
               (tie ? ", tied into the net as it stands" : ", the net made again around them");
      queue_.push_back(std::move(p));
    }
    return;
  }
}

// A net that would slide at one tension: its knots are kinked crossings of assistant curves.
// The shortest net has the fewest (eq. 2 negated), so more of its knots are straight crossings
// of key loops.
void NetRepair::propose_shortest(const NetState& current) {
  Proposal p;
  p.kind = Proposal::Kind::kShortest;
  p.answers = Stage::kTighten;
  p.reason = "the tightened net would slide at one tension (" +
             std::to_string(current.tightened->stats.sliding_knots) + " knots)";
  p.text = "choose the shortest net instead of the longest (the fewest assistant curves)";
  queue_.push_back(std::move(p));
}

// A net that does not hold at one tension (or no net): a net of loops alone around the object as
// a whole — cross-sections through the centroid, each settled as a closed geodesic, the
// straightest that cross cleanly knotted where they cross, so both ropes pass straight through
// every knot (decision 051).
// As for key loops (decision 061): a loop with no room for two knots (round one bar of a
// lattice, a hole's wall) cannot be a loop of the cage.
std::vector<Polyline> NetRepair::with_knot_room(std::vector<Polyline> starts) const {
  starts.erase(std::remove_if(starts.begin(), starts.end(),
                              [&](const Polyline& l) { return polyline_length(l) < kLoopKnotRoom * scene_.knot_size; }),
               starts.end());
  return starts;
}

void NetRepair::propose_cage(const NetState& current) {
  if (!scene_.surface) return;
  KeyLoopsOptions o;
  o.fallback.principal_sections_only = true;
  KeyLoopsResult sections = fallback_key_loops(*scene_.surface, o);  // for the field: reinforcement loops follow it
  if (sections.loops.empty()) return;
  const std::string reason = !current.failure.empty()     ? current.failure
                             : !current.unwritable.empty() ? current.unwritable
                             : !current.tightened          ? "first, a net whose knots are straight crossings (decision 062)"
                                                           : "the tightened net would slide at one tension (" +
                                                                 std::to_string(current.tightened->stats.sliding_knots) + " knots)";
  // Three starts, in turn, all through the centroid: the cross-sections normal to the principal
  // axes (each component a loop), their convex hulls in their planes (round the whole object,
  // across its hollows), and the sections and hulls of 13 planes. Each time the cage takes at
  // most three of the straightest loops that cross cleanly, as a parcel is tied with three
  // ribbons (the paper's simplicity, §3: every loop more is knots more, each a place the cage may
  // not settle, and a try of many loops costs most; decision 062). Where none of those holds,
  // the principal sections once more with as many loops as cross cleanly (a ring needs a loop
  // through its hole and round each side of it), only where the cap cut the first start's cage
  // short (drop_uncapped).
  struct Start {
    CageStarts which;
    int max_loops;
    const char* what;
  };
  const Start starts[] = {
      {CageStarts::kPrincipalSections, kParcelLoops, " cross-sections through the centroid normal to the principal axes"},
      {CageStarts::kPrincipalHulls, kParcelLoops, " loops round the object in its principal planes (the sections' hulls)"},
      {CageStarts::kThirteenPlanes, kParcelLoops, " loops round the object in 13 planes through its centroid (sections and hulls)"},
      {CageStarts::kPrincipalSections, 0,
       " cross-sections through the centroid normal to the principal axes (as many as cross cleanly)"}};
  int id = 0;
  for (const auto& [which, max_loops, what] : starts) {
    Proposal p;
    p.kind = Proposal::Kind::kCage;
    p.cage_id = id++;
    if (max_loops == 0) p.cage_uncaps = 0;  // the first start's, all the loops that cross cleanly
    p.answers = Stage::kTighten;
    p.add_loops = sections.loops;
    p.cage_starts = with_knot_room(cage_loop_starts(*scene_.surface, which));
    if (p.cage_starts.size() < 2) continue;
    // And the same kinds of loop in vertical planes through the plumb line: a cage that holds
    // is lifted only where its rope runs over the top (decision 054).
    const std::vector<Polyline> lifting =
        with_knot_room(lifting_loop_starts(*scene_.surface, scene_.center_of_gravity, scene_.up, which));
    p.cage_starts.insert(p.cage_starts.end(), lifting.begin(), lifting.end());
    p.cage_max_loops = max_loops;
    p.reason = reason;
    p.text = "make a cage of the straightest of " + std::to_string(p.cage_starts.size()) + what +
             ", each settled as a closed geodesic, knotted where they cross";
    queue_.push_back(std::move(p));
  }
}

// A cage of three loops or more that was not kept: the same starts, settled as they were, less
// the loop through the most of its knots that did not settle (or, where it was written, would
// slide at one tension); ties, and a cage refused with no knot to blame, the least straight.
// Both loops through such a knot are counted: blaming only the more bent strand there lost three
// development cages that hold (decision 056).
// A loop that cannot be joined in is left out (decision 053); the others may then hold. Tried
// next, before the cage's other starts.
void NetRepair::propose_cage_without_a_loop(const NetState& tried, const Proposal& cage) {
  if (tried.cage_chosen.size() < 3 || !tried.tightened) return;
  const TightenStats& st = tried.tightened->stats;
  std::vector<int> bad = st.unsettled_knots;
  if (tried.unwritable.empty())
    for (size_t k = 0; k < st.one_tension.size(); ++k)
      if (st.one_tension[k].friction_held > st.residual_tol) bad.push_back(static_cast<int>(k));
  std::vector<int> blamed(tried.cage_settled.size(), 0);
  for (int k : bad)
    if (k >= 0 && k < static_cast<int>(tried.cage_knot_loops.size()))
      for (int l : tried.cage_knot_loops[k]) ++blamed[l];
  int worst = -1;
  for (int l : tried.cage_chosen)
    if (worst < 0 || blamed[l] > blamed[worst] ||
        (blamed[l] == blamed[worst] && tried.cage_settled[l].max_pull > tried.cage_settled[worst].max_pull))
      worst = l;
  Proposal p = cage;
  p.cage_left_out = tried.cage_left_out;  // with the loops left out as the cage was made
  p.cage_left_out.push_back(worst);
  p.cage_settled = tried.cage_settled;
  // One loop fewer, none in its place: the cage only shrinks, so a start's tries are at most
  // its loops less two (another start's loop taking the place is another cage, not a repair).
  p.cage_max_loops = static_cast<int>(tried.cage_chosen.size()) - 1;
  p.reason = "the cage of " + std::to_string(tried.cage_chosen.size()) + " loops did not hold (" + net_outcome(tried) + ")";
  p.text = "make the cage again without its loop " + std::to_string(worst) + " (at " + std::to_string(blamed[worst]) +
           " of the " + std::to_string(bad.size()) + " knots that did not hold)";
  queue_.push_front(std::move(p));
}

// Key loops that gave no net at all: the fallback loops alone, from the cross field on.
void NetRepair::propose_sections(const NetState& current) {
  if (!scene_.surface) return;
  KeyLoopsOptions o;
  o.knot_size = scene_.knot_size;
  KeyLoopsResult sections = fallback_key_loops(*scene_.surface, o);
  if (sections.loops.empty()) return;
  bool same = sections.loops.size() == current.loops.loops.size();
  for (const KeyLoop& l : current.loops.loops) same = same && l.source == LoopSource::kFallback;
  if (same) return;  // these are the loops it had
  Proposal p;
  p.kind = Proposal::Kind::kRemakeAround;
  p.replace_loops = true;
  p.answers = Stage::kSelect;
  p.add_loops = std::move(sections.loops);
  p.reason = current.failure;
  p.text = "make the net again around " + std::to_string(p.add_loops.size()) +
           " fallback loops (cross-sections around the principal axes) instead of the key loops";
  queue_.push_back(std::move(p));
}

bool NetRepair::judge(const NetState& current, const NetState& tried, const Proposal& proposal, double seconds,
                      long long work) {
  bool keep = false;
  if (proposal.kind == Proposal::Kind::kPaper)
    keep = true;  // it replaces no net: what it makes, or the reason it makes none, is the run's
  else if (proposal.kind == Proposal::Kind::kShortest)
    keep = holds_at_one_tension(tried);
  else if (proposal.kind == Proposal::Kind::kCage)  // a cage that holds, and lifts better than the one that holds now
    keep = holds_at_one_tension(tried) &&
           (!holds_at_one_tension(current) || (tried.hoist && current.hoist && plans_better(*tried.hoist, *current.hoist)));
  else if (!current.failure.empty())
    keep = tried.failure.empty() && tried.selection.has_value();  // a net where there was none
  else  // a better plan, on a net that holds at one tension wherever the current one does
    keep = tried.hoist && current.hoist && plans_better(*tried.hoist, *current.hoist) &&
           (holds_at_one_tension(tried) || !holds_at_one_tension(current));
  Attempt a;
  a.stage = stage_name(proposal.answers);
  a.reason = proposal.reason;
  a.proposal = proposal.text;
  a.outcome = std::string(keep ? "kept: " : "not kept: ") + net_outcome(tried);
  a.seconds = seconds;
  a.work = work;
  attempts_.push_back(std::move(a));
  if (proposal.kind == Proposal::Kind::kPaper) {
    ++paper_tries_;
    paper_work_ += work;
  }
  // A cage that does not settle is tried again without a loop only while no net holds; one that
  // settles is repaired no further, and holds the search only if it lifts (decision 063).
  if (!keep && proposal.kind == Proposal::Kind::kCage && !holds_at_one_tension(current))
    propose_cage_without_a_loop(tried, proposal);
  if (proposal.kind == Proposal::Kind::kCage && proposal.cage_left_out.empty() &&
      proposal.cage_max_loops > 0 && static_cast<int>(tried.cage_chosen.size()) < proposal.cage_max_loops)
    drop_uncapped(proposal.cage_id);
  if (keep && proposal.kind == Proposal::Kind::kCage && cage_search_goes_on(tried)) {
    // The kept cage is reinforced first (the paper's remedy, §5.2); the other starts after.
    later_cages_.insert(later_cages_.begin(), queue_.begin(), queue_.end());
  }
  if (keep) {
    queue_.clear();
    exhausted_ = false;
    reinforce_step_ = 0;
  }
  return keep;
}

}  // namespace ropenet
