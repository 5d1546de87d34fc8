#pragma once
// Reads one backend's options (the YAML under `backends.<stage>`) field by field and, at the
// end, rejects any key no field asked for, naming it with its full path so typos do not go
// unseen: "backends.grounding.max_token is not an option of the vlm backend".
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/core/error.hpp"

namespace travel::model {

// A file option as the shell would read it: "~" and "~/..." are under $HOME.
inline std::filesystem::path expand_home(const std::string& text) {
  if (text != "~" && text.rfind("~/", 0) != 0) return text;
  const char* home = std::getenv("HOME");
  const std::filesystem::path base = home && *home ? home : "";
  return text.size() <= 2 ? base : base / text.substr(2);
}

class OptionReader {
 public:
  // `path` is where the options live ("backends.grounding"), `kind` the backend reading them.
  OptionReader(YAML::Node options, std::string path, std::string kind)
      : options_(std::move(options)), path_(std::move(path)), kind_(std::move(kind)) {}

  template <typename T>
  T get(const std::string& key, T fallback) {
    used_.insert(key);
    if (!options_ || !options_[key] || options_[key].IsNull()) return fallback;
    try {
      return options_[key].as<T>();
    } catch (const YAML::Exception& e) {
      throw Error(where(key) + " has the wrong type (" + e.what() + ")");
    }
  }

  template <typename T>
  T require(const std::string& key) {
    used_.insert(key);
    if (!options_ || !options_[key] || options_[key].IsNull())
      throw Error(where(key) + " is required by the " + kind_ + " backend");
    return get<T>(key, T{});
  }

  bool has(const std::string& key) const { return options_ && options_[key] && !options_[key].IsNull(); }

  // The YAML node of a nested section (`server:`), empty if absent.
  YAML::Node section(const std::string& key) {
    used_.insert(key);
    return options_ ? options_[key] : YAML::Node();
  }

  std::string where(const std::string& key) const { return path_ + "." + key; }
  const std::string& path() const { return path_; }

  void reject_unknown() const {
    if (!options_ || !options_.IsMap()) return;
    for (const auto& kv : options_) {
      const std::string key = kv.first.as<std::string>();
      if (!used_.count(key)) throw Error(where(key) + " is not an option of the " + kind_ + " backend");
    }
  }

 private:
  YAML::Node options_;
  std::string path_;
  std::string kind_;
  std::set<std::string> used_;
};

}  // namespace travel::model
