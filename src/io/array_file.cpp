// A command's JSON output => named arrays for .npz / .mat (twip/io/array_file.hpp).
#include <stdexcept>

#include "twip/io/array_file.hpp"

namespace twip {
namespace {

using nlohmann::json;

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

bool all_of(const json& list, bool (json::*test)() const) {
  for (const json& item : list)
    if (!(item.*test)()) return false;
  return true;
}

/// An array's name, kind and shape; the caller fills the values of its kind.
NamedArray array_of(const std::string& name, NamedArray::Kind kind, std::vector<std::size_t> shape) {
  NamedArray a;
  a.name = name;
  a.kind = kind;
  a.shape = std::move(shape);
  return a;
}

NamedArray real_array(const std::string& name, std::vector<std::size_t> shape, std::vector<double> values) {
  NamedArray a = array_of(name, NamedArray::Kind::real, std::move(shape));
  a.real = std::move(values);
  return a;
}

NamedArray integer_array(const std::string& name, std::vector<std::size_t> shape,
                         std::vector<std::int64_t> values) {
  NamedArray a = array_of(name, NamedArray::Kind::integer, std::move(shape));
  a.integer = std::move(values);
  return a;
}

/// [[re, im], ...] => complex 1-D.
NamedArray complex_array(const std::string& name, const json& pairs) {
  NamedArray a = array_of(name, NamedArray::Kind::complex, {pairs.size()});
  for (const json& z : pairs) a.complex.emplace_back(z.at(0).get<double>(), z.at(1).get<double>());
  return a;
}

NamedArray text_array(const std::string& name, std::vector<std::size_t> shape, std::vector<std::string> text) {
  NamedArray a = array_of(name, NamedArray::Kind::text, std::move(shape));
  a.text = std::move(text);
  return a;
}

/// Rows of numbers (all the same length) => (rows, cols).
NamedArray matrix_array(const std::string& name, const json& rows) {
  std::vector<double> values;
  const std::size_t cols = rows.front().size();
  for (const json& row : rows) {
    if (row.size() != cols || !all_of(row, &json::is_number))
      throw std::invalid_argument("arrays_from_json: " + name + ": ragged or non-numeric matrix");
    for (const json& x : row) values.push_back(x.get<double>());
  }
  return real_array(name, {rows.size(), cols}, values);
}

void add_list(const std::string& name, const json& list, std::vector<NamedArray>& out) {
  if (ends_with(name, "eigenvalues") && all_of(list, &json::is_array)) out.push_back(complex_array(name, list));
  else if (!list.empty() && all_of(list, &json::is_number_integer))
    out.push_back(integer_array(name, {list.size()}, list.get<std::vector<std::int64_t>>()));
  else if (all_of(list, &json::is_number)) out.push_back(real_array(name, {list.size()}, list.get<std::vector<double>>()));
  else if (all_of(list, &json::is_string)) out.push_back(text_array(name, {list.size()}, list.get<std::vector<std::string>>()));
  else if (!list.empty() && all_of(list, &json::is_array)) out.push_back(matrix_array(name, list));
  else throw std::invalid_argument("arrays_from_json: " + name + ": a list of mixed values");
}

void add(const std::string& name, const json& value, std::vector<NamedArray>& out) {
  if (value.is_null()) return;
  if (value.is_object()) {
    for (const auto& [key, member] : value.items()) add(name.empty() ? key : name + "_" + key, member, out);
  } else if (value.is_array()) {
    add_list(name == "states" ? "state_names" : name == "inputs" ? "input_names" : name, value, out);
  } else if (value.is_string()) {
    out.push_back(text_array(name, {}, {value.get<std::string>()}));
  } else if (value.is_boolean()) {
    out.push_back(real_array(name, {}, {value.get<bool>() ? 1.0 : 0.0}));
  } else if (value.is_number_integer()) {  // a rank or a count: int64, not float64
    out.push_back(integer_array(name, {}, {value.get<std::int64_t>()}));
  } else {
    out.push_back(real_array(name, {}, {value.get<double>()}));
  }
}

}  // namespace

std::vector<NamedArray> arrays_from_json(const nlohmann::json& json) {
  std::vector<NamedArray> out;
  add("", json, out);
  return out;
}

const std::vector<std::string>& array_file_formats() {
  static const std::vector<std::string> names{"json", "npz", "mat"};
  return names;
}

}  // namespace twip
