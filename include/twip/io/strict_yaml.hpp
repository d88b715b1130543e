#pragma once
/// @file The strict YAML reader of every YAML input (experiment and robot files): nodes with
/// their key path, duplicate and non-name keys refused, and every error naming the file, the
/// key path and the value as written ("source: key: value: problem", twip/errors.hpp).
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace twip::yaml {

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

/// Reads an experiment file (at most 1 MiB) whole and refuses, anywhere in it, keys that are
/// not plain names, keys given twice in one mapping and documents expanding (through aliases)
/// to more than 10^6 nodes.
Field load_file(const std::string& path);

/// `node` in flow style ("[1, 2]", "{a: 1}"), shortened for a message.
std::string flow_text(const YAML::Node& node);

/// The value as the user wrote it, tag included: "" for null, quotes kept ("\"1.2\""), other
/// tags shown ("!!str 1.2"), lists and mappings in flow style; shortened for a message.
std::string written_text(const YAML::Node& node);

/// "path: malformed YAML at line L, column C: why" (line and column 1-based).
std::string malformed_yaml(const std::string& path, const YAML::Mark& mark, const std::string& why);

/// The number of documents in `text`, counted through the parser's events: yaml-cpp 0.7's
/// LoadAll never returns on a ',' where a document should start (see the .cpp). Throws
/// InputError malformed_yaml(path, ..., "unexpected ','") there; YAML::Exception for other
/// malformed text.
std::size_t count_documents(const std::string& text, const std::string& path);

}  // namespace twip::yaml
