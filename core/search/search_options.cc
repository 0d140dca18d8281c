#include "core/search/search_options.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace sgplan::search {

absl::Status SearchOptions::Validate(int num_levels) const {
  if (!(w1 >= 1.0) || !std::isfinite(w1)) return absl::InvalidArgumentError(absl::StrCat("w1 must be >= 1, got ", w1));
  if (!(w2 >= 1.0) || !std::isfinite(w2)) return absl::InvalidArgumentError(absl::StrCat("w2 must be >= 1, got ", w2));
  if (!(w1_decay > 0.0 && w1_decay < 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat("w1_decay must be in (0, 1), got ", w1_decay));
  }
  if (!(w2_decay > 0.0 && w2_decay < 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat("w2_decay must be in (0, 1), got ", w2_decay));
  }
  if (anchor_heuristic == nullptr) return absl::InvalidArgumentError("anchor_heuristic is required");
  if (queues.size() > 30) return absl::InvalidArgumentError(absl::StrCat("at most 30 queues, got ", queues.size()));
  for (size_t i = 0; i < queues.size(); ++i) {
    if (queues[i].heuristic == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("queues[", i, "].heuristic is required"));
    }
    if (queues[i].level < 0 || queues[i].level >= num_levels) {
      return absl::InvalidArgumentError(
          absl::StrCat("queues[", i, "].level = ", queues[i].level, " outside [0, ", num_levels, ")"));
    }
  }
  return absl::OkStatus();
}

}  // namespace sgplan::search
