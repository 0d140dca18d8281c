// SearchTables: everything one AMRA* run allocates per state, as one movable value — the state -> slot table
// (mapped lazily from the kernel), the slot records, the heuristic cache, the open queues and INCONS. All of it
// is flat: freeing it is a handful of unmaps (the big arrays live on huge pages), never a walk over states. A
// search hands its tables to the caller when it ends (AmraStar::TakeTables, PlanOptions::keep_tables), so a
// caller holding something for the search — a server's plan slot — can give that back first and free the
// tables after.
#ifndef SGPLAN_CORE_SEARCH_SEARCH_TABLES_H_
#define SGPLAN_CORE_SEARCH_SEARCH_TABLES_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/huge_page_allocator.h"
#include "core/search/intrusive_heap.h"
#include "core/search/search_domain.h"
#include "core/search/zeroed_table.h"

namespace sgplan::search {

// One stored state of the search.
struct SearchSlot {
  double g;
  StateId state;
  uint32_t parent;  // slot index, kNone for the start
  uint32_t action;
  uint8_t closed;  // bit 0: anchor; bit 1 + r: closed at level r
  uint8_t incons;
};

struct SearchTables {
  ZeroedTable<uint32_t> slot_of;  // state -> slot + 1; 0 = none (pages on demand)
  uint64_t num_states = 0;        // entries of slot_of
  common::HugeVector<SearchSlot> slots;
  common::HugeVector<double> h_cache;  // [slot * heuristics + k], NaN until computed
  std::vector<IntrusiveHeap> open;
  std::vector<uint32_t> incons;

  // Bytes held (the lazily mapped state table by its touched pages).
  size_t MemoryBytes() const;
  // Frees everything now.
  void Release() { *this = SearchTables(); }
};

inline size_t SearchTables::MemoryBytes() const {
  size_t bytes = slots.capacity() * sizeof(SearchSlot) + h_cache.capacity() * sizeof(double) +
                 incons.capacity() * sizeof(uint32_t);
  bytes += slot_of.ResidentBytes();
  for (const IntrusiveHeap& h : open) bytes += h.MemoryBytes();
  return bytes;
}

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_SEARCH_TABLES_H_
