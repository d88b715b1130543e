#pragma once
// Strict readers over yaml-cpp nodes: every error names the file, the key path and the value.
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace twip::yaml_fields {

/// A node with the path it was reached by ("controllers[1].eta") and its file.
struct Field {
  YAML::Node node;
  std::string path;
  std::string file;

  Field child(const std::string& key) const;  ///< node[key]; may be undefined
  Field item(size_t index) const;
  bool has(const std::string& key) const;
  std::string text() const;  ///< the value as written, for messages

  [[noreturn]] void fail(const std::string& problem) const;
  /// Fails on any key of this mapping not in `allowed`, naming the closest allowed key.
  void only_keys(const std::set<std::string>& allowed) const;
  void require_map() const;
  void require_sequence() const;

  double number() const;
  double number_or(const std::string& key, double fallback) const;
  std::string string() const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  bool boolean() const;
  long integer(long min, long max) const;  ///< a whole number in [min, max]
  std::vector<double> numbers() const;  ///< a sequence of numbers
};

Field load_file(const std::string& path);

}  // namespace twip::yaml_fields
