// The event handler behind ParseSparkDsgJson: nlohmann-json's SAX events of a Spark-DSG file turned straight
// into DsgNode / DsgEdge records, without a DOM (a 10^5-place file is ~100 MB of JSON; a DOM of it is several
// times that and slow to build). Keys sgplan does not use are skipped. Each record is checked when its object
// closes, with errors naming it; the nesting depth is bounded.
#ifndef SGPLAN_CORE_SCENE_SPARK_DSG_SAX_H_
#define SGPLAN_CORE_SCENE_SPARK_DSG_SAX_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "core/scene/spark_dsg_format.h"

namespace sgplan::scene {

class DsgSaxReader final : public nlohmann::json_sax<nlohmann::json> {
 public:
  DsgSaxReader(DsgFile* file, int max_depth) : file_(file), max_depth_(max_depth) {}

  bool null() override { return Scalar(Value::kNull, 0, 0, nullptr); }
  bool boolean(bool) override { return Scalar(Value::kOther, 0, 0, nullptr); }
  bool number_integer(number_integer_t v) override {
    return Scalar(Value::kSigned, v, static_cast<double>(v), nullptr);
  }
  bool number_unsigned(number_unsigned_t v) override {
    return Scalar(Value::kUnsigned, static_cast<int64_t>(v), static_cast<double>(v), nullptr, v);
  }
  bool number_float(number_float_t v, const string_t&) override { return Scalar(Value::kFloat, 0, v, nullptr); }
  bool string(string_t& v) override { return Scalar(Value::kString, 0, 0, &v); }
  bool binary(binary_t&) override { return Scalar(Value::kOther, 0, 0, nullptr); }
  bool start_object(std::size_t) override { return Open(/*object=*/true); }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(/*object=*/false); }
  bool end_array() override { return Close(); }
  bool key(string_t& k) override {
    key_ = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override;

  // The first error ("" when none), and whether the top level had "nodes" and "edges".
  const std::string& error() const { return error_; }
  bool saw_nodes() const { return saw_nodes_; }
  bool saw_edges() const { return saw_edges_; }

 private:
  enum class Ctx : uint8_t {
    kTop,
    kSkip,
    kNodes,
    kEdges,
    kNode,
    kEdge,
    kAttributes,
    kPosition,
    kBox,
    kBoxMin,
    kBoxMax
  };
  enum class Value : uint8_t { kNull, kSigned, kUnsigned, kFloat, kString, kOther };

  // A node being read: what its keys said so far.
  struct Pending {
    bool id_ok = false, layer_ok = false, attributes_ok = false, type_ok = false, distance_seen = false;
    uint64_t id = 0;
    int64_t layer = 0;
    std::string type, name, box_type;
    std::vector<double> position, box_min, box_max;  // NaN for entries that are not finite numbers
    bool position_seen = false, box_seen = false, box_min_seen = false, box_max_seen = false;
    double distance = 0;
    int64_t label = -1;
    // Back to empty, keeping the buffers (one node after another, 10^5 times).
    void Reset() {
      id_ok = layer_ok = attributes_ok = type_ok = distance_seen = false;
      position_seen = box_seen = box_min_seen = box_max_seen = false;
      id = 0, layer = 0, distance = 0, label = -1;
      type.clear(), name.clear(), box_type.clear();
      position.clear(), box_min.clear(), box_max.clear();
    }
  };
  struct PendingEdge {
    bool source_ok = false, target_ok = false;
    uint64_t source = 0, target = 0;
  };

  bool Scalar(Value kind, int64_t integer, double number, const std::string* text, uint64_t unsigned_value = 0);
  bool Open(bool object);
  bool Close();
  Ctx ChildContext(bool object);
  bool Fail(std::string message);
  bool FinishNode();
  bool FinishEdge();
  std::string Where() const;

  DsgFile* file_;
  int max_depth_;
  std::vector<Ctx> stack_;
  std::string key_;
  std::string error_;
  Pending node_;
  PendingEdge edge_;
  size_t node_index_ = 0;
  size_t edge_index_ = 0;
  bool saw_nodes_ = false;
  bool saw_edges_ = false;
};

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SPARK_DSG_SAX_H_
