// Waiting on something another thread finishes (a load in flight, a lock) while honouring a stop condition that
// arrives as a flag: the wait is cut into short tries and the Interrupt is polled between them.
#ifndef SGPLAN_CORE_COMMON_WAIT_POLLING_H_
#define SGPLAN_CORE_COMMON_WAIT_POLLING_H_

#include <string>

#include "absl/functional/function_ref.h"
#include "absl/status/status.h"
#include "absl/time/time.h"
#include "core/common/interrupt.h"

namespace sgplan::common {

// Calls `try_for(period)` — which waits at most `period` and says whether the thing is done — until it is done
// (OK) or `stop` (may be null: wait for good) fires: then `stop`'s status, "<what> cancelled after <done>".
inline absl::Status WaitPolling(const Interrupt* stop, absl::FunctionRef<bool(absl::Duration)> try_for,
                                const std::string& done, const std::string& what) {
  constexpr absl::Duration kPeriod = absl::Milliseconds(5);
  while (!try_for(kPeriod)) {
    if (stop != nullptr && stop->Stopped()) return stop->ToStatus(done, what);
  }
  return absl::OkStatus();
}

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_WAIT_POLLING_H_
