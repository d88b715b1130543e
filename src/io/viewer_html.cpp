// Shared pieces of the viewer page and report.html (viewer_html.hpp).
#include "viewer_html.hpp"

#include <algorithm>
#include <stdexcept>

namespace twip {

/// Text for an HTML element's content or attribute value.
std::string html_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// JSON safe inside <script type="application/json">: '<' occurs only inside JSON strings,
/// where \u003c means the same, so no "</script>" or "<!--" of a label can end the element.
std::string script_safe_json(const nlohmann::json& value) {
  // Invalid UTF-8 (a label from a damaged file) becomes U+FFFD rather than an exception.
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

/// The template with each "{{name}}" replaced, in one pass over the template (so a value
/// holding "{{...}}", e.g. a label, is never substituted); every field must occur.
std::string fill_template(const std::string& page,
                          const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string out;
  std::size_t from = 0, used = 0;
  for (std::size_t at = page.find("{{"); at != std::string::npos; at = page.find("{{", from)) {
    const std::size_t end = page.find("}}", at);
    if (end == std::string::npos) break;
    const std::string name = page.substr(at + 2, end - at - 2);
    const auto field =
        std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.first == name; });
    if (field == fields.end())
      throw std::logic_error("web template: unknown field {{" + name + "}}");
    out += page.substr(from, at - from) + field->second;
    from = end + 2;
    ++used;
  }
  if (used != fields.size()) throw std::logic_error("web template: a field is missing");
  return out + page.substr(from);
}

}  // namespace twip
