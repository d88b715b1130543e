#pragma once
/// @file Filling the web templates (web/viewer/viewer.html, web/report/report.html).
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace twip {

/// Text for an HTML element's content or attribute value.
std::string html_escaped(const std::string& text);
/// JSON safe inside <script type="application/json">: '<' occurs only inside JSON strings,
/// where \u003c means the same, so no "</script>" or "<!--" in a label can end the element.
std::string script_safe_json(const nlohmann::json& value);
/// The template with each "{{name}}" replaced, in one pass over the template (so a value
/// holding "{{...}}", e.g. a label, is never substituted); every field must occur.
std::string fill_template(const std::string& page,
                          const std::vector<std::pair<std::string, std::string>>& fields);

}  // namespace twip
