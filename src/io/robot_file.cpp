/// @file Reading robot files through the strict YAML reader (twip/io/robot_file.hpp).
#include "twip/io/robot_file.hpp"

#include <string>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/input_file.hpp"
#include "twip/io/input_keys.hpp"
#include "twip/io/strict_yaml.hpp"

namespace twip {
namespace {

/// A model file is a dozen lines; anything beyond this is the wrong file (or /dev/zero).
constexpr InputFileKind kModelFile{"model file", std::size_t{1} << 20,
                                   "a model file is a few `key: value` lines"};

YAML::Node parse_single_mapping(const std::string& text, const std::string& path) {
  const std::string expected =
      "; expected one mapping of `key: value` lines, e.g. `chassis_mass: 1.13`";
  YAML::Node root;
  try {
    const std::size_t documents = yaml::count_documents(text, path);
    if (documents == 0) throw InputError(path + ": file is empty" + expected);
    if (documents > 1)
      throw InputError(path + ": file holds " + std::to_string(documents) + " YAML documents" +
                       expected);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml::malformed_yaml(path, e.mark, e.msg));
  }
  if (root.IsMap()) return root;
  if (root.IsSequence()) throw InputError(path + ": top level is a list" + expected);
  if (root.IsScalar())
    throw InputError(path + ": top level is the scalar '" + shorten_for_message(root.Scalar()) +
                     "'" + expected);
  throw InputError(path + ": top level is empty" + expected);
}

double parse_value_node(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (!node.IsScalar()) {
    const char* kind = node.IsSequence() ? "a list" : node.IsMap() ? "a mapping" : "empty";
    throw input_error(path, key, yaml::written_text(node),
                      std::string("must be a number, not ") + kind);
  }
  // Tag "!" marks a quoted scalar: YAML says that is a string, whatever it looks like.
  if (node.Tag() != "?")
    throw input_error(path, key, yaml::written_text(node),
                      "must be a plain number (quoted or tagged values are strings)");
  return parse_number(node.Scalar(), path, key);
}

/// One `key: value` line into `params`: a known key, given once, with a valid value.
void read_entry(const YAML::Node& key_node, const YAML::Node& value_node, const std::string& path,
                SeenKeys& seen, RobotParams& params) {
  const std::string key = key_node.IsScalar() ? shorten_for_message(key_node.Scalar())
                                              : yaml::written_text(key_node);
  const ParamField* field = key_node.IsScalar() ? find_robot_param(key) : nullptr;
  if (field == nullptr)
    throw input_error(path, key, yaml::written_text(value_node), unknown_robot_param_problem(key));
  const int line = key_node.Mark().line + 1;
  if (const auto first_line = seen.add(key, line))
    throw input_error(path, key, yaml::written_text(value_node),
                      duplicated_key_problem(*first_line, line));
  const double value = parse_value_node(value_node, path, key);
  check_robot_param(*field, value, path, value_node.Scalar());
  params.*(field->member) = value;
}

}  // namespace

RobotParams load_robot_params(const std::string& path) {
  const YAML::Node root = parse_single_mapping(read_input_file(path, kModelFile), path);
  SeenKeys seen;
  RobotParams params;  // optional keys keep their defaults
  for (auto it = root.begin(); it != root.end(); ++it)
    read_entry(it->first, it->second, path, seen, params);
  for (const ParamField& field : robot_param_fields())
    if (field.required && !seen.contains(field.key))
      throw input_error(path, field.key, "<missing>",
                        std::string("required key is missing (") + field.unit + ")");
  // The values passed one by one; the cross-field rule (inertia triangle) needs them all.
  validate_robot_params(params, path);
  return params;
}

}  // namespace twip
