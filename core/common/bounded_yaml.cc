// Counting pass over yaml-cpp's events, then YAML::Load, both reading through an interruptible buffer.
#include "core/common/bounded_yaml.h"

#include <istream>
#include <streambuf>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/common/limit_status.h"
#include "core/common/status_macros.h"
#include "yaml-cpp/eventhandler.h"
#include "yaml-cpp/parser.h"

namespace sgplan::common {
namespace {

// Serves `text` in small chunks and ends it early once the interrupt has fired: the parser then stops at the
// next chunk, and the caller reports the interrupt instead of whatever the truncated text made of it.
class InterruptibleBuffer : public std::streambuf {
 public:
  InterruptibleBuffer(absl::string_view text, const Interrupt* interrupt) : text_(text), interrupt_(interrupt) {}

 protected:
  int_type underflow() override {
    if (offset_ >= text_.size()) return traits_type::eof();
    if (interrupt_ != nullptr && interrupt_->Stopped()) return traits_type::eof();
    const size_t n = std::min(kChunk, text_.size() - offset_);
    char* begin = const_cast<char*>(text_.data() + offset_);  // read only: no putback of other characters
    setg(begin, begin, begin + n);
    offset_ += n;
    return traits_type::to_int_type(*begin);
  }

 private:
  static constexpr size_t kChunk = 4096;
  absl::string_view text_;
  const Interrupt* interrupt_;
  size_t offset_ = 0;
};

// Thrown out of the parser by the counting handler.
struct CountingStopped {
  absl::Status status;
};

class CountingHandler : public YAML::EventHandler {
 public:
  CountingHandler(absl::string_view source, const YamlLimits& limits, const Interrupt* interrupt)
      : source_(source), limits_(limits), interrupt_(interrupt) {}

  const YamlCounts& counts() const { return counts_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (++counts_.aliases > limits_.max_aliases) {
      Stop(LimitExceededError(absl::StrCat(Where(mark), ": more than ", limits_.max_aliases, " YAML aliases"),
                              "yaml_aliases"));
    }
    const auto it = anchor_nodes_.find(anchor);
    if (it == anchor_nodes_.end()) {
      Stop(absl::InvalidArgumentError(absl::StrCat(Where(mark), ": a YAML alias refers to a node that contains it")));
    }
    Add(mark, it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct OpenCollection {
    YAML::anchor_t anchor;
    uint64_t nodes_before;
  };

  std::string Where(const YAML::Mark& mark) const { return absl::StrCat(source_, ":", mark.line + 1); }
  [[noreturn]] static void Stop(absl::Status status) { throw CountingStopped{std::move(status)}; }

  void Add(const YAML::Mark& mark, uint64_t nodes) {
    if (interrupt_ != nullptr && interrupt_->Poll(poll_counter_)) {
      Stop(interrupt_->ToStatus(absl::StrCat(counts_.nodes, " YAML nodes"), "YAML parse"));
    }
    counts_.nodes += nodes;
    if (counts_.nodes > limits_.max_nodes) {
      Stop(LimitExceededError(absl::StrCat(Where(mark), ": the document expands to more than ", limits_.max_nodes,
                                           " YAML nodes (aliases counted at every use)"),
                              "yaml_nodes"));
    }
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    if (anchor != YAML::NullAnchor) anchor_nodes_[anchor] = 1;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    open_.push_back({anchor, counts_.nodes - 1});
  }
  // An anchored collection is known once closed; an alias to it before then is a cycle.
  void Close() {
    const OpenCollection done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) anchor_nodes_[done.anchor] = counts_.nodes - done.nodes_before;
  }

  absl::string_view source_;
  const YamlLimits& limits_;
  const Interrupt* interrupt_;
  uint32_t poll_counter_ = 0;
  YamlCounts counts_;
  std::vector<OpenCollection> open_;
  absl::flat_hash_map<YAML::anchor_t, uint64_t> anchor_nodes_;
};

absl::Status BadYaml(absl::string_view source, const YAML::Exception& e) {
  return absl::InvalidArgumentError(
      absl::StrCat(source, ":", e.mark.line + 1, ":", e.mark.column + 1, ": invalid YAML: ", e.msg));
}

}  // namespace

absl::Status ValidateYamlLimits(const YamlLimits& limits) {
  if (limits.max_bytes == 0) return absl::InvalidArgumentError("YAML limit max_bytes must be positive");
  if (limits.max_nodes == 0) return absl::InvalidArgumentError("YAML limit max_nodes must be positive");
  return absl::OkStatus();
}

absl::StatusOr<YAML::Node> LoadBoundedYaml(absl::string_view text, absl::string_view source, const YamlLimits& limits,
                                           const Interrupt* interrupt, YamlCounts* counts) {
  SGPLAN_RETURN_IF_ERROR(ValidateYamlLimits(limits));
  if (text.size() > limits.max_bytes) {
    return LimitExceededError(
        absl::StrCat(source, " has ", text.size(), " bytes of YAML, over the limit of ", limits.max_bytes),
        "yaml_bytes");
  }
  auto interrupted = [&](const char* phase) {
    return interrupt != nullptr && interrupt->Stopped()
               ? interrupt->ToStatus(absl::StrCat(phase, " of ", text.size(), " bytes"), "YAML parse")
               : absl::OkStatus();
  };
  try {
    InterruptibleBuffer buffer(text, interrupt);
    std::istream in(&buffer);
    YAML::Parser parser(in);
    CountingHandler handler(source, limits, interrupt);
    parser.HandleNextDocument(handler);
    SGPLAN_RETURN_IF_ERROR(interrupted("counting"));
    if (counts != nullptr) *counts = handler.counts();
  } catch (const CountingStopped& stopped) {
    return stopped.status;
  } catch (const YAML::Exception& e) {
    SGPLAN_RETURN_IF_ERROR(interrupted("counting"));
    return BadYaml(source, e);
  }
  try {
    InterruptibleBuffer buffer(text, interrupt);
    std::istream in(&buffer);
    YAML::Node root = YAML::Load(in);
    SGPLAN_RETURN_IF_ERROR(interrupted("loading"));
    return root;
  } catch (const YAML::Exception& e) {
    SGPLAN_RETURN_IF_ERROR(interrupted("loading"));
    return BadYaml(source, e);
  }
}

}  // namespace sgplan::common
