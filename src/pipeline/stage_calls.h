// The stages as the pipeline calls them: each stage's options taken from the run's, its figures
// told to the progress log. Plain functions of their inputs; none keeps state.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ropenet/assembly/instructions.h"
#include "ropenet/core/params.h"
#include "ropenet/core/progress.h"
#include "ropenet/repair/repair.h"
#include "ropenet/intake/intake.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/network/tie_in_loop.h"

namespace ropenet {

/// Rejects options no stage can work with (UsageError) and inputs over the size limit (InputError).
void check_run_options(const RunOptions& options, const RawMesh& input, const std::string& input_path);

IntakeResult call_intake(const RawMesh& input, const RunOptions& options, Progress* progress);
KeyLoopsResult call_key_loops(const IntakeResult& intake, const RunOptions& options, Progress* progress);
CrossField call_cross_field(const IntakeResult& intake, const std::vector<KeyLoop>& loops, Progress* progress);
TraceResult call_assistant_curves(const IntakeResult& intake, const std::vector<KeyLoop>& loops,
                                  const CrossField& field, const RunOptions& options, Progress* progress);
/// Curve selection (eqs. 2–9) without the net's left-out curves and loops, at most `node_limit`
/// branch-and-bound subproblems per solve. Throws NoNetError.
SelectResult call_selection(const IntakeResult& intake, const NetState& net, long node_limit, const RunOptions& options,
                            Progress* progress);
/// Tightening (paper §5.1), measured (tightness eq. 14, penetration) where the net may be
/// written; `unwritable` says why it may not (empty if it may). `max_work`: surface queries it
/// may make, both tightenings of a cage together (0: no bound but the step counts).
TightenResult call_tightening(const IntakeResult& intake, const RopeGraph& net, const RunOptions& options,
                              Progress* progress, std::string& unwritable, bool one_tension = false,
                              long long max_work = 0);
/// The loop of `cage` to leave out where, its ropes shortened between the knots (not moved) at
/// `clearance`, a strand folds (decision 056): a knot's ropes leave the cage's order (the more
/// bent strand there is blamed), or a loop's two arcs between the same two knots are drawn onto
/// one path (ropes_lie_on_each_other, which refuses the tightened cage too). Its loop is then no
/// closed geodesic between these knots. Of the loops folding at the most knots, the least
/// straight as settled; −1 if none folds. A strand that only bends sharply is not blamed: round
/// a thin part the surface takes the bend, and moving the knots may balance it. The strands are
/// shortened as the tightening shortens them, held where friction `friction` (the rope on the
/// object's μ, of which they get the verdict's share) holds them.
int folded_cage_loop(const TriMesh& surface, double clearance, double friction, const CageResult& cage);
/// What a run's cage tries share (docs/decisions/065-cage-tries-share-their-work.md): each
/// start as settled (a start depends on the object alone, so a later try's same start settles
/// the same), the cross field and curves of the sections they are all made around, and the
/// cages already tightened. A try whose cage is one of those is not tightened again.
struct CageMemo {
  std::vector<std::pair<Polyline, ClosedGeodesicResult>> settled;  ///< start -> as settled
  std::vector<KeyLoop> field_loops;  ///< the loops `field` and `curves` were made around
  std::optional<CrossField> field;
  TraceResult curves;
  std::vector<RopeGraph> tightened;  ///< cages as made (untightened) whose tightening ran to its end
};
/// Whether two cages as made are the same net: the same knots (within `tol`) joined by the same
/// edges along the same paths (every point of each within `tol` of its match).
bool same_cage(const RopeGraph& a, const RopeGraph& b, double tol);
/// The cage (network/cage_net.h) around the net's loops, as a selection of no curves; the
/// loops as settled, those in the cage and each knot's two into `net`; a loop that folds at a
/// knot (folded_cage_loop) is left out and the cage grown again. Starts `memo` has settled are
/// not settled again, and a cage `memo` has tightened is not made again (NoNetError). Throws
/// NoNetError.
SelectResult call_cage(const IntakeResult& intake, NetState& net, const RunOptions& options, Progress* progress,
                       CageMemo* memo = nullptr);
HoistResult call_hoist(const IntakeResult& intake, const RopeGraph& net, const RunOptions& options, Progress* progress);
/// The rope's circuit (paper §5.3) into `net`, from the highest knot, and the guide.
AssemblyGuide call_assembly(const IntakeResult& intake, RopeGraph& net, const RunOptions& options, Progress* progress);

/// The tie-in of reinforcement loops into a tightened net (the knot size apart from its knots).
TieInOptions tie_in_options(const IntakeResult& intake, const RunOptions& options);
/// The repair's options from the run's.
NetRepairOptions repair_options(const IntakeResult& intake, const RunOptions& options);

/// Progress that passes notes on and keeps facts back: a repair try that is not kept must not
/// leave its knots or lengths in the log (the kept net's facts are told at the end).
class NotesOnly : public Progress {
 public:
  explicit NotesOnly(Progress* to) : to_(to) {}
  void note(const std::string& text) override {
    if (to_) to_->note(text);
  }

 private:
  Progress* to_;
};

/// The facts of the net a run ends with.
void tell_net_facts(const NetState& net, Progress* progress);

}  // namespace ropenet
