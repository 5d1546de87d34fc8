#include "common/env/observation_coverage.hpp"

#include <unordered_set>

#include <nlohmann/json.hpp>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"

namespace travel {

namespace {

// Collects the keys of a JSON object without building the values.
class TopLevelKeys : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::unordered_set<std::string> keys;
  bool is_object = false;
  std::string error;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    if (depth_++ == 0) is_object = true;
    return true;
  }
  bool key(string_t& name) override {
    if (depth_ == 1) keys.insert(name);
    return true;
  }
  bool end_object() override { return --depth_, true; }
  bool start_array(std::size_t) override { return ++depth_, true; }
  bool end_array() override { return --depth_, true; }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    error = "not JSON at byte " + std::to_string(position) + " (" + e.what() + ")";
    return false;
  }

 private:
  bool value() const { return true; }
  int depth_ = 0;
};

// The viewpoints a file names; false where the file is absent.
bool read_keys(const std::filesystem::path& file, std::unordered_set<std::string>& keys) {
  if (!std::filesystem::exists(file)) return false;
  std::string bytes;
  read_file_bytes(file, bytes);
  TopLevelKeys sax;
  nlohmann::json::sax_parse(bytes, &sax);
  if (!sax.error.empty()) throw Error(file.string() + ": " + sax.error);
  if (!sax.is_object) throw Error(file.string() + ": expected an object {viewpoint: ...}");
  keys = std::move(sax.keys);
  return true;
}

std::string gap(const char* kind, bool file, size_t missing, int viewpoints) {
  if (!file) return kind;
  return std::string(kind) + " at " + std::to_string(missing) + " of " + std::to_string(viewpoints) + " viewpoints";
}

}  // namespace

std::vector<std::string> ObservationCoverage::gaps() const {
  std::vector<std::string> out;
  if (!captions_file || !without_captions.empty())
    out.push_back(gap("captions", captions_file, without_captions.size(), viewpoints));
  if (!objects_file || !without_objects.empty())
    out.push_back(gap("objects", objects_file, without_objects.size(), viewpoints));
  return out;
}

ObservationCoverage observation_coverage(const DataRoot& root, const NavGraph& full) {
  ObservationCoverage coverage;
  coverage.viewpoints = full.size();
  std::unordered_set<std::string> captions, objects;
  coverage.captions_file = read_keys(root.captions(full.scan()), captions);
  coverage.objects_file = read_keys(root.objects(full.scan()), objects);
  for (const auto& id : full.ids()) {
    if (coverage.captions_file && !captions.count(id)) coverage.without_captions.push_back(id);
    if (coverage.objects_file && !objects.count(id)) coverage.without_objects.push_back(id);
  }
  return coverage;
}

}  // namespace travel
