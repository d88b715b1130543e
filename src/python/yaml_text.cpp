// Python values => YAML text, so keyword arguments are read by the experiment file's own
// readers (the same checks and messages as a file). Text rather than built nodes: the readers
// tell plain scalars (numbers) from quoted ones (strings) by the tag a parser gives them.
#include "yaml_text.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <pybind11/numpy.h>

#include "twip/errors.hpp"

namespace twip::python {
namespace {

std::string number_text(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  // The shortest form that reads back as x (17 digits round-trip every double): messages
  // echo the value as the user wrote it (0.1, not 0.10000000000000001).
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, x);
    if (std::strtod(text, nullptr) == x) break;
  }
  return text;
}

/// A name a YAML parser reads back as that string when written plain: letters, digits and _
/// starting with a letter, and no word YAML 1.1 reads as a bool or null.
bool plain_name(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (const char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  std::string lower;
  for (const char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"y", "n", "yes", "no", "true", "false", "on", "off", "null"})
    if (lower == word) return false;
  return true;
}

/// A YAML scalar for `s`: plain for a name (messages then echo it as a file would show it),
/// else double-quoted (its escapes are JSON's).
std::string quoted(const std::string& s) {
  if (plain_name(s)) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

/// The experiment file's size limit (strict_yaml.cpp): keyword arguments are read as such a
/// file's entries, so a value whose text would exceed it is refused while it is converted,
/// before its whole length costs conversion time (a list of 10^6 disturbances).
constexpr std::size_t kMaxText = std::size_t{1} << 20;

void check_size(const std::string& text, const py::handle& v, const std::string& source,
                const std::string& key) {
  if (text.size() > kMaxText)
    throw input_error(source, key, "a " + py::str(py::type::of(v).attr("__name__")).cast<std::string>() +
                                       " of " + std::to_string(py::len(v)) + " items",
                      "more than 1 MiB as YAML, the size an experiment file may have (each "
                      "list's own limit is lower: docs/python.md)");
}

bool is_number(const py::handle& v) {
  return !py::isinstance<py::str>(v) && !py::isinstance<py::bool_>(v) &&
         (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) ||
          py::hasattr(v, "__float__"));
}

}  // namespace

std::string yaml_text(const py::handle& v, const std::string& source, const std::string& key) {
  if (v.is_none()) return "null";
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, py::module_::import("numpy").attr("bool_")))
    return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return quoted(v.cast<std::string>());
  if (py::isinstance<py::array>(v)) return yaml_text(v.attr("tolist")(), source, key);
  if (is_number(v)) return number_text(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
  if (py::isinstance<py::dict>(v)) {
    std::string out;
    for (const auto& [name, item] : v.cast<py::dict>()) {
      const std::string text = py::str(name).cast<std::string>();
      out += (out.empty() ? "{" : ", ") + quoted(text) + ": " + yaml_text(item, source, key + "." + text);
      check_size(out, v, source, key);
    }
    return out.empty() ? "{}" : out + "}";
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out;
    size_t i = 0;
    for (const py::handle item : v) {
      out += (out.empty() ? "[" : ", ") + yaml_text(item, source, key + "[" + std::to_string(i++) + "]");
      check_size(out, v, source, key);
    }
    return out.empty() ? "[]" : out + "]";
  }
  throw input_error(source, key, repr_for_message(v),
                    "expected a number, a string, a bool, a list or a dict");
}

py::object diagonal_if_square(const py::handle& value, const std::string& source,
                              const std::string& key) {
  const py::module_ np = py::module_::import("numpy");
  if (!py::isinstance<py::array>(value) && !py::isinstance<py::list>(value)) return py::reinterpret_borrow<py::object>(value);
  py::array m;
  try {
    m = np.attr("asarray")(value, "dtype"_a = "float64");
  } catch (const py::error_already_set&) {
    return py::reinterpret_borrow<py::object>(value);  // not numbers: the reader names it
  }
  if (m.ndim() != 2 || m.shape(0) != m.shape(1) || m.shape(0) < 2) return py::reinterpret_borrow<py::object>(value);
  const auto a = m.unchecked<double, 2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j)
      if (i != j && a(i, j) != 0.0)
        throw input_error(source, key + "[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                          number_text(a(i, j)),
                          "the weights are diagonal: give the diagonal (6 or 2 numbers) or a "
                          "diagonal matrix");
  return np.attr("diagonal")(m).attr("tolist")();
}

}  // namespace twip::python
