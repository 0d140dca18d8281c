#include "server/plan_update_json.h"

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "server/http_json_api.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// An update without a path prints its path as this: the one place the printed text changes with the path. The
// fields before it are numbers, and a quote inside a JSON string is escaped, so its first match is the field.
constexpr char kEmptyPath[] = "\"path\":[]";
constexpr size_t kEmptyPathKeyLength = sizeof(kEmptyPath) - 3;  // up to the "["

// The elements of a printed array of waypoints (empty if `array` is not one). Each is an object whose first field
// is "node" (field 1, printed first), and a quote inside a string is escaped, so this occurs only between two.
std::vector<absl::string_view> WaypointElements(absl::string_view array) {
  constexpr absl::string_view kBetween = "},{\"node\":";
  std::vector<absl::string_view> elements;
  if (array.size() <= 2 || array.front() != '[' || array.back() != ']') return elements;
  const absl::string_view inner = array.substr(1, array.size() - 2);
  size_t from = 0;
  for (size_t at; (at = inner.find(kBetween, from)) != absl::string_view::npos; from = at + 2) {
    elements.push_back(inner.substr(from, at + 1 - from));
  }
  elements.push_back(inner.substr(from));
  return elements;
}

}  // namespace

PlanUpdateJson::PlanUpdateJson(WaypointJsonCache& waypoints) : waypoints_(waypoints) {
  AppendMessageJson(v1::PlanUpdate(), &empty_json_);
  path_value_at_ = empty_json_.find(kEmptyPath);
  if (path_value_at_ != std::string::npos) path_value_at_ += kEmptyPathKeyLength;
}

void PlanUpdateJson::Append(v1::PlanUpdate& update, std::string* out) {
  v1::PlanUpdate path_only;
  path_only.mutable_path()->Swap(update.mutable_path());
  std::string head;
  AppendMessageJson(update, &head);
  const size_t path_at = head.find(kEmptyPath);
  const std::string* path = path_at == std::string::npos ? nullptr : PathJson(path_only);
  update.mutable_path()->Swap(path_only.mutable_path());
  if (path == nullptr) {  // not the text expected: print the whole update as it is
    AppendMessageJson(update, out);
    return;
  }
  out->append(head, 0, path_at + kEmptyPathKeyLength);
  out->append(*path);
  out->append(head, path_at + sizeof(kEmptyPath) - 1);
}

const std::string* PlanUpdateJson::PathJson(const v1::PlanUpdate& path_only) {
  if (path_value_at_ == std::string::npos) return nullptr;
  std::string bytes = path_only.SerializeAsString();  // no map fields, so the same path gives the same bytes
  if (!path_json_.empty() && bytes == path_bytes_) return &path_json_;
  if (!ArrayThroughCache(path_only, &path_json_)) {
    path_json_.clear();
    return nullptr;
  }
  path_bytes_ = std::move(bytes);
  ++paths_printed_;
  return &path_json_;
}

bool PlanUpdateJson::ArrayOf(const v1::PlanUpdate& path_only, std::string* array) const {
  std::string full;
  AppendMessageJson(path_only, &full);
  // `full` is the empty update's text with its "[]" replaced by the path's array; check that it is.
  const size_t tail = empty_json_.size() - path_value_at_ - 2;
  if (full.size() < empty_json_.size() || full.compare(0, path_value_at_, empty_json_, 0, path_value_at_) != 0 ||
      full.compare(full.size() - tail, tail, empty_json_, empty_json_.size() - tail, tail) != 0) {
    return false;
  }
  array->assign(full, path_value_at_, full.size() - empty_json_.size() + 2);
  return true;
}

bool PlanUpdateJson::ArrayThroughCache(const v1::PlanUpdate& path_only, std::string* array) {
  const int n = path_only.path_size();
  std::vector<std::string> keys(n), texts(n);
  std::vector<int> unseen_at;
  v1::PlanUpdate unseen;
  for (int i = 0; i < n; ++i) {
    keys[i] = path_only.path(i).SerializeAsString();
    if (waypoints_.Find(keys[i], &texts[i])) continue;
    unseen_at.push_back(i);
    *unseen.add_path() = path_only.path(i);
  }
  if (!unseen_at.empty()) {
    std::string printed;
    if (!ArrayOf(unseen, &printed)) return false;
    const std::vector<absl::string_view> elements = WaypointElements(printed);
    if (elements.size() != unseen_at.size()) return false;
    for (size_t k = 0; k < elements.size(); ++k) {
      texts[unseen_at[k]] = std::string(elements[k]);
      waypoints_.Insert(std::move(keys[unseen_at[k]]), texts[unseen_at[k]]);
    }
  }
  waypoints_from_cache_ += n - unseen_at.size();
  *array = absl::StrCat("[", absl::StrJoin(texts, ","), "]");
  return true;
}

}  // namespace sgplan::server
