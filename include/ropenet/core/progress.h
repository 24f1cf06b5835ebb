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
};

}  // namespace ropenet
