// ZeroedTable<T>: a fixed-size array of zero bytes mapped straight from the kernel (anonymous mmap), so only the
// pages a search touches cost time and memory, and every allocation starts zeroed without a memset (calloc may
// hand back reused heap memory and then has to clear all of it). For state-indexed tables over V x Q.
#ifndef SGPLAN_CORE_SEARCH_ZEROED_TABLE_H_
#define SGPLAN_CORE_SEARCH_ZEROED_TABLE_H_

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace sgplan::search {

template <typename T>
class ZeroedTable {
 public:
  ZeroedTable() = default;
  // `dense`: the caller will touch most of it (a plain Dijkstra), so ask for transparent huge pages.
  explicit ZeroedTable(size_t n, bool dense = false) : bytes_(n == 0 ? sizeof(T) : n * sizeof(T)) {
    void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) {
      bytes_ = 0;
      return;
    }
    if (dense) madvise(p, bytes_, MADV_HUGEPAGE);  // advisory
    data_ = static_cast<T*>(p);
  }
  ~ZeroedTable() { Release(); }
  ZeroedTable(const ZeroedTable&) = delete;
  ZeroedTable& operator=(const ZeroedTable&) = delete;
  ZeroedTable(ZeroedTable&& o) noexcept : data_(std::exchange(o.data_, nullptr)), bytes_(std::exchange(o.bytes_, 0)) {}
  ZeroedTable& operator=(ZeroedTable&& o) noexcept {
    if (this != &o) {
      Release();
      data_ = std::exchange(o.data_, nullptr);
      bytes_ = std::exchange(o.bytes_, 0);
    }
    return *this;
  }

  bool ok() const { return data_ != nullptr; }
  // The bytes of the pages touched so far (mincore): what the table really holds, not its mapped size.
  size_t ResidentBytes() const {
    if (data_ == nullptr) return 0;
    const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
    std::vector<unsigned char> resident((bytes_ + page - 1) / page);
    if (mincore(data_, bytes_, resident.data()) != 0) return bytes_;  // unknown: the whole mapping
    size_t pages = 0;
    for (unsigned char r : resident) pages += r & 1;
    return pages * page;
  }
  T* data() { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }

 private:
  void Release() {
    if (data_ != nullptr) munmap(data_, bytes_);
    data_ = nullptr;
  }
  T* data_ = nullptr;
  size_t bytes_ = 0;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_ZEROED_TABLE_H_
