// Enum fields of requests checked against the values the API defines: proto3 keeps an unknown number as it was
// sent (e.g. PlannerConfig 99), and a switch's default branch would otherwise quietly run something else.
#ifndef SGPLAN_SERVER_ENUM_FIELDS_H_
#define SGPLAN_SERVER_ENUM_FIELDS_H_

#include <google/protobuf/generated_enum_reflection.h>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace sgplan::server {

// InvalidArgument naming `field`, the number sent and the known values when `value` is none of `type`'s.
absl::Status CheckEnumValue(const google::protobuf::EnumDescriptor& type, int value, absl::string_view field);

template <typename Enum>
absl::Status CheckEnumField(Enum value, absl::string_view field) {
  return CheckEnumValue(*google::protobuf::GetEnumDescriptor<Enum>(), static_cast<int>(value), field);
}

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_ENUM_FIELDS_H_
