// Spark-DSG JSON: symbol printing, content detection, and the parse entry point over the SAX reader.
#include "core/scene/spark_dsg_format.h"

#include <cctype>
#include <cmath>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/scene/spark_dsg_sax.h"

namespace sgplan::scene {
namespace {

constexpr uint64_t kIndexMask = (uint64_t{1} << 56) - 1;

}  // namespace

std::string FormatNodeSymbol(uint64_t symbol) {
  const unsigned char category = static_cast<unsigned char>(symbol >> 56);
  if (std::isalpha(category))
    return absl::StrCat(std::string(1, static_cast<char>(category)), "(", symbol & kIndexMask, ")");
  return absl::StrCat(symbol);
}

bool LooksLikeSparkDsgJson(absl::string_view bytes) {
  size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  if (start >= bytes.size() || bytes[start] != '{') return false;
  // Spark-DSG writes its keys sorted, so "directed", "edges" and "layer_ids" open the file; the native JSON
  // format has none of them.
  const absl::string_view head = bytes.substr(start, 4096);
  return absl::StrContains(head, "\"layer_ids\"") ||
         (absl::StrContains(head, "\"edges\"") && absl::StrContains(head, "\"directed\""));
}

absl::StatusOr<DsgFile> ParseSparkDsgJson(absl::string_view bytes, absl::string_view source,
                                          const DsgParseLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": ", bytes.size(), " bytes, over the Spark-DSG limit of ", limits.max_bytes));
  }
  DsgFile file;
  DsgSaxReader reader(&file, limits.max_depth);
  const bool parsed = nlohmann::json::sax_parse(bytes.begin(), bytes.end(), &reader);
  if (!parsed || !reader.error().empty()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", reader.error().empty() ? "not JSON" : reader.error()));
  }
  if (!reader.saw_nodes() || !reader.saw_edges()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not a Spark-DSG scene graph (no top-level \"",
                                                   reader.saw_nodes() ? "edges" : "nodes", "\" array)"));
  }
  return file;
}

}  // namespace sgplan::scene
