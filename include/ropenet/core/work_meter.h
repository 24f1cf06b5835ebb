// The run's work, counted so that it does not depend on the machine: every query of a surface
// (nearest point, segment crossing, points near, winding number) adds one. Budgets of the
// searches that may run long (the repair's tries) are set in these units, so the same input
// ends the same way however fast or loaded the machine is (issue 29, item 4: bounded, and
// deterministic). The count is the process's; a reader takes differences.
#pragma once

#include <atomic>

namespace ropenet {

namespace detail {
inline std::atomic<long long> surface_queries{0};
}

/// One query of a surface made (any thread).
inline void count_surface_query() { detail::surface_queries.fetch_add(1, std::memory_order_relaxed); }

/// Surface queries made by this process so far.
inline long long surface_queries_made() { return detail::surface_queries.load(std::memory_order_relaxed); }

}  // namespace ropenet
