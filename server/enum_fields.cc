#include "server/enum_fields.h"

#include <google/protobuf/descriptor.h>

#include "absl/strings/str_cat.h"

namespace sgplan::server {

absl::Status CheckEnumValue(const google::protobuf::EnumDescriptor& type, int value, absl::string_view field) {
  if (type.FindValueByNumber(value) != nullptr) return absl::OkStatus();
  std::string known;
  for (int i = 0; i < type.value_count(); ++i) {
    absl::StrAppend(&known, i == 0 ? "" : ", ", type.value(i)->name(), " = ", type.value(i)->number());
  }
  return absl::InvalidArgumentError(
      absl::StrCat(field, " = ", value, " is not a ", type.name(), " value (known: ", known, ")"));
}

}  // namespace sgplan::server
