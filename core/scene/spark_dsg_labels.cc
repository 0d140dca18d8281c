#include "core/scene/spark_dsg_labels.h"

#include <yaml-cpp/yaml.h>

#include "absl/strings/str_cat.h"

namespace sgplan::scene {

absl::StatusOr<LabelNames> ParseLabelSpace(absl::string_view yaml, absl::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not YAML: ", e.what()));
  }
  const YAML::Node list = root.IsMap() ? root["label_names"] : YAML::Node();
  if (!list.IsSequence()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": no 'label_names' list of {label, name}"));
  }
  LabelNames names;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node entry = list[i];
    int64_t label = 0;
    std::string name;
    try {
      label = entry["label"].as<int64_t>();
      name = entry["name"].as<std::string>();
    } catch (const YAML::Exception&) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": label_names[", i, "] (line ", entry.Mark().line + 1,
                                                     ") needs an integer 'label' and a 'name'"));
    }
    if (name.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": label ", label, " has an empty name"));
    if (!names.emplace(label, std::move(name)).second) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": label ", label, " is named twice"));
    }
  }
  return names;
}

}  // namespace sgplan::scene
