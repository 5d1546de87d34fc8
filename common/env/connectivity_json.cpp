#include "common/env/connectivity_json.hpp"

#include <optional>

#include <nlohmann/json.hpp>

#include "common/core/error.hpp"

namespace travel {

namespace {

// One entry of the array as read; `valid` is false where the field had the wrong type.
struct RawEntry {
  bool has_included = false, included_valid = false, included = false;
  bool has_image_id = false, image_id_valid = false;
  std::string image_id;
  bool has_pose = false, pose_valid = false;
  std::vector<double> pose;
  bool has_unobstructed = false, unobstructed_valid = false;
  std::vector<char> unobstructed;  // 1 where the flag is the boolean true
};

class ConnectivityReader : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::vector<RawEntry> entries;
  std::string problem;  // the structural error that stopped the parse, if any
  std::optional<std::string> syntax_error;

  bool null() override { return scalar(Kind::kOther, 0.0, false, nullptr); }
  bool boolean(bool value) override { return scalar(Kind::kBoolean, 0.0, value, nullptr); }
  bool number_integer(number_integer_t value) override {
    return scalar(Kind::kNumber, static_cast<double>(value), false, nullptr);
  }
  bool number_unsigned(number_unsigned_t value) override {
    return scalar(Kind::kNumber, static_cast<double>(value), false, nullptr);
  }
  bool number_float(number_float_t value, const string_t&) override { return scalar(Kind::kNumber, value, false, nullptr); }
  bool string(string_t& value) override { return scalar(Kind::kString, 0.0, false, &value); }
  bool binary(binary_t&) override { return scalar(Kind::kOther, 0.0, false, nullptr); }

  bool start_object(std::size_t) override {
    if (skipping()) return open();
    if (depth_ == 0) return fail("expected a JSON array of viewpoints");
    if (depth_ == 1) {
      entries.emplace_back();
      field_ = Field::kNone;
      return open();
    }
    other_value();  // an object as a field's value or as an element of pose / unobstructed
    return skip();
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override {
    if (skipping()) return open();
    if (depth_ == 0) return open();
    if (depth_ == 1) return fail("entry " + std::to_string(entries.size()) + ": expected an object");
    if (depth_ == 2 && (field_ == Field::kPose || field_ == Field::kUnobstructed)) {
      RawEntry& e = entries.back();
      if (field_ == Field::kPose) e.pose_valid = true;
      else e.unobstructed_valid = true;
      return open();
    }
    other_value();
    return skip();
  }
  bool end_array() override { return close(); }
  bool key(string_t& name) override {
    if (skipping() || depth_ != 2) return true;
    RawEntry& e = entries.back();
    field_ = Field::kNone;  // a repeated key replaces the earlier value, as in a parsed document
    if (name == "image_id") {
      field_ = Field::kImageId;
      e.has_image_id = true, e.image_id_valid = false, e.image_id.clear();
    } else if (name == "included") {
      field_ = Field::kIncluded;
      e.has_included = true, e.included_valid = false;
    } else if (name == "pose") {
      field_ = Field::kPose;
      e.has_pose = true, e.pose_valid = false, e.pose.clear();
    } else if (name == "unobstructed") {
      field_ = Field::kUnobstructed;
      e.has_unobstructed = true, e.unobstructed_valid = false, e.unobstructed.clear();
    }
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& error) override {
    syntax_error = error.what();
    return false;
  }

 private:
  enum class Kind { kBoolean, kNumber, kString, kOther };
  enum class Field { kNone, kImageId, kIncluded, kPose, kUnobstructed };

  bool skipping() const { return skip_from_ >= 0; }
  bool open() {
    ++depth_;
    return true;
  }
  bool skip() {
    skip_from_ = depth_;
    return open();
  }
  bool close() {
    --depth_;
    if (depth_ == skip_from_) skip_from_ = -1;
    return true;
  }
  bool fail(std::string why) {
    problem = std::move(why);
    return false;
  }

  // A value that is not a scalar where one was read: the field or array element is unusable.
  void other_value() {
    if (depth_ == 2) {
      scalar_at_field(Kind::kOther, 0.0, false, nullptr);
    } else if (depth_ == 3) {
      RawEntry& e = entries.back();
      if (field_ == Field::kPose) {
        e.pose_valid = false;
        e.pose.push_back(0.0);
      } else if (field_ == Field::kUnobstructed) {
        e.unobstructed.push_back(0);
      }
    }
  }

  bool scalar(Kind kind, double number, bool boolean, const std::string* text) {
    if (skipping()) return true;
    if (depth_ == 0) return fail("expected a JSON array of viewpoints");
    if (depth_ == 1) return fail("entry " + std::to_string(entries.size()) + ": expected an object");
    if (depth_ == 2) {
      scalar_at_field(kind, number, boolean, text);
    } else if (depth_ == 3) {
      RawEntry& e = entries.back();
      if (field_ == Field::kPose) {
        if (kind != Kind::kNumber) e.pose_valid = false;
        e.pose.push_back(number);
      } else if (field_ == Field::kUnobstructed) {
        e.unobstructed.push_back(kind == Kind::kBoolean && boolean ? 1 : 0);
      }
    }
    return true;
  }

  void scalar_at_field(Kind kind, double, bool boolean, const std::string* text) {
    RawEntry& e = entries.back();
    switch (field_) {
      case Field::kImageId:
        e.image_id_valid = kind == Kind::kString;
        if (text) e.image_id = *text;
        break;
      case Field::kIncluded:
        e.included_valid = kind == Kind::kBoolean;
        e.included = boolean;
        break;
      case Field::kPose:
      case Field::kUnobstructed:
      case Field::kNone:
        break;  // pose and unobstructed stay invalid: not arrays
    }
  }

  int depth_ = 0;       // containers open
  int skip_from_ = -1;  // while a subtree nobody reads is passed over: the depth it opened at
  Field field_ = Field::kNone;
};

}  // namespace

ConnectivityGraph parse_connectivity_json(std::string_view text, const std::string& source) {
  ConnectivityReader reader;
  if (!nlohmann::json::sax_parse(text, &reader)) {
    if (reader.syntax_error) throw Error(source + ": malformed JSON (" + *reader.syntax_error + ")");
    throw Error(source + ": " + (reader.problem.empty() ? std::string("unreadable") : reader.problem));
  }
  const auto& entries = reader.entries;
  const size_t n = entries.size();
  ConnectivityGraph graph;
  std::vector<int> new_index(n, -1);
  for (size_t i = 0; i < n; ++i) {
    const RawEntry& e = entries[i];
    const std::string where = source + ": entry " + std::to_string(i);
    if (!e.has_included) throw Error(where + ": field 'included' is missing");
    if (!e.included_valid) throw Error(where + ": field 'included' must be true or false");
    if (!e.included) continue;
    if (!e.has_pose || !e.pose_valid || e.pose.size() != 16) throw Error(where + ": field 'pose' must hold 16 numbers");
    if (!e.has_image_id) throw Error(where + ": field 'image_id' is missing");
    if (!e.image_id_valid) throw Error(where + ": field 'image_id' must be a string");
    if (!e.has_unobstructed || !e.unobstructed_valid || e.unobstructed.size() != n)
      throw Error(where + ": field 'unobstructed' must be an array of one flag per viewpoint");
    new_index[i] = static_cast<int>(graph.ids.size());
    graph.ids.push_back(e.image_id);
    graph.positions.emplace_back(e.pose[3], e.pose[7], e.pose[11]);
  }
  for (size_t i = 0; i < n; ++i) {
    if (new_index[i] < 0) continue;
    for (size_t j = i + 1; j < n; ++j)
      if (new_index[j] >= 0 && entries[i].unobstructed[j]) graph.edges.emplace_back(new_index[i], new_index[j]);
  }
  return graph;
}

}  // namespace travel
