// Progress reporting: stages tell what they are doing; the CLI decides how to show it.
#pragma once

#include <functional>
#include <string>

namespace ropenet {

/// Receives progress events. The default implementation ignores everything.
class Progress {
 public:
  virtual ~Progress() = default;
  virtual void stage_begin(const std::string& /*stage*/) {}
  virtual void stage_end(const std::string& /*stage*/, double /*seconds*/) {}
  /// Fraction of the current stage done, in [0, 1].
  virtual void fraction(double /*done*/) {}
  /// A line for the log (warnings, decisions such as "input wrapped").
  virtual void note(const std::string& /*text*/) {}
  /// A measured figure of the run so far ("knots", "rope_length_unit", …), so that a batch
  /// summary has them even for a run that stops before writing its result.
  virtual void fact(const std::string& /*key*/, double /*value*/) {}
  virtual void fact(const std::string& /*key*/, const std::string& /*value*/) {}
};

}  // namespace ropenet
