#pragma once
// The experiment-file schema: each part of a file (scenario, payload, a controller kind's
// options, ...) declares its keys once, as a Section of Keys (name, member, unit, one-line doc),
// in the spirit of Drake's Serialize(Archive*) with DRAKE_NVP. The declaration drives reading
// (unknown-key checks and did-you-mean from the declared names, defaults), the experiment.json
// writer and the key reference docs/experiment_files.md (a test regenerates it).
// Cross-field checks (sweep values possible, names unique, ...) stay code after the read.
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/format.hpp"
#include "twip/io/strict_yaml.hpp"

namespace twip::schema {

using yaml::Field;

/// One key of a section of S.
template <class S>
struct Key {
  std::string name;
  std::string unit;  ///< SI unit of a number ("s", "m", "V"); "" for none
  std::string doc;   ///< one line for the key reference
  bool required = false;
  /// Reads the key's field (present, or absent when required: the read then names it missing).
  /// Empty for a key the part's code reads (it needs other parts of the file).
  std::function<void(const Field&, S&)> read;
  /// Empty for a key the file has but experiment.json does not (it holds the resolved value
  /// under another key, e.g. a sweep's `scale` becomes its `values`).
  std::function<nlohmann::json(const S&)> write;
  /// The values a text key takes (choice()); empty for any other key. --help lists them.
  std::vector<std::string> choices = {};
  /// The number a sweep or bisection sets: the key's own (index -1) or item `index` of its
  /// list; nullptr for another index. Empty for a key sweeps cannot set (set by number(),
  /// numbers() and the callers' own numeric keys; resolve_parameter reads it).
  std::function<double*(S&, long index)> slot = {};
};

/// A key the part's code reads (it needs other parts of the file) but that is written to
/// experiment.json as it is: `member` as JSON.
template <class S, class T>
Key<S> code_read_key(std::string name, T S::*member, std::string doc, bool required = false) {
  return {std::move(name), "", std::move(doc), required, nullptr,
          [member](const S& s) { return nlohmann::json(s.*member); }};
}

/// A key the part's code reads and writes (it needs other parts of the file, or its JSON form
/// differs): declared here for the allowed keys and the reference only.
template <class S>
Key<S> code_key(std::string name, std::string unit, std::string doc, bool required = false) {
  return {std::move(name), std::move(unit), std::move(doc), required, nullptr, nullptr};
}

template <class S>
using Section = std::vector<Key<S>>;

/// A fail-on-bad-value check of a number read from `field`.
using NumberCheck = std::function<void(const Field& field, double value)>;

/// The slot of a number member (a sweep sets it as a whole: no index).
template <class S, class Member>
std::function<double*(S&, long)> number_slot(Member member) {
  return [member](S& s, long index) { return index < 0 ? &(s.*member) : nullptr; };
}

template <class S>
Key<S> number(std::string name, double S::*member, std::string unit, std::string doc,
              NumberCheck check = nullptr) {
  return {std::move(name), std::move(unit), std::move(doc), false,
          [member, check](const Field& f, S& s) {
            s.*member = f.number();
            if (check) check(f, s.*member);
          },
          [member](const S& s) { return nlohmann::json(s.*member); }, {},
          number_slot<S>(member)};
}

/// A whole number in [min, max].
template <class S>
Key<S> whole_number(std::string name, long S::*member, long min, long max, std::string doc) {
  return {std::move(name), "", std::move(doc), false,
          [member, min, max](const Field& f, S& s) { s.*member = f.integer(min, max); },
          [member](const S& s) { return nlohmann::json(s.*member); }};
}

/// A list of exactly `count` numbers.
template <class S>
Key<S> numbers(std::string name, std::vector<double> S::*member, size_t count, std::string unit,
               std::string doc) {
  return {std::move(name), std::move(unit), std::move(doc), false,
          [member, count](const Field& f, S& s) {
            s.*member = f.numbers();
            if ((s.*member).size() != count) f.fail("needs " + std::to_string(count) + " numbers");
          },
          [member](const S& s) { return nlohmann::json(s.*member); }, {},
          [member](S& s, long index) -> double* {
            std::vector<double>& list = s.*member;
            return index >= 0 && static_cast<size_t>(index) < list.size() ? &list[index] : nullptr;
          }};
}

template <class S>
Key<S> text(std::string name, std::string S::*member, std::string doc) {
  return {std::move(name), "", std::move(doc), false,
          [member](const Field& f, S& s) { s.*member = f.string(); },
          [member](const S& s) { return nlohmann::json(s.*member); }};
}

/// A key of S that is a key of its part `member` (e.g. PISMC's pole-placement keys).
template <class S, class Part>
Section<S> nested(const Section<Part>& part, Part S::*member) {
  Section<S> keys;
  for (const Key<Part>& k : part)
    keys.push_back({k.name, k.unit, k.doc, k.required,
                    [read = k.read, member](const Field& f, S& s) { read(f, s.*member); },
                    [write = k.write, member](const S& s) { return write(s.*member); },
                    k.choices,
                    k.slot ? std::function<double*(S&, long)>(
                                 [slot = k.slot, member](S& s, long i) { return slot(s.*member, i); })
                           : nullptr});
  return keys;
}

/// A sweep parameter of a section, its name parsed once: where its number lives in an S, and
/// the key's unit.
template <class S>
struct ResolvedParameter {
  std::function<double*(S&)> locate;
  std::string unit;
};

/// "eta" (a number key) or "Q[3]" (item 3 of a list key) against `section`; empty when no
/// key with a slot has that name or the index is past the defaults' list (an S{}).
template <class S>
std::optional<ResolvedParameter<S>> resolve_parameter(const Section<S>& section,
                                                      const std::string& name) {
  std::string base = name;
  long index = -1;
  const size_t open = name.find('[');
  if (open != std::string::npos) {
    if (name.back() != ']' || open + 2 >= name.size()) return std::nullopt;
    const std::string digits = name.substr(open + 1, name.size() - open - 2);
    if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    base = name.substr(0, open);
    index = std::stol(digits);
  }
  for (const Key<S>& k : section) {
    if (k.name != base || !k.slot) continue;
    S defaults{};
    if (!k.slot(defaults, index)) return std::nullopt;
    return ResolvedParameter<S>{[slot = k.slot, index](S& s) { return slot(s, index); }, k.unit};
  }
  return std::nullopt;
}

/// A text key whose value is one of `names` (refused otherwise, listing them).
template <class S>
Key<S> choice(std::string name, std::string S::*member, const std::vector<std::string>& names,
              std::string doc) {
  return {std::move(name), "", std::move(doc), false,
          [member, names](const Field& f, S& s) {
            s.*member = f.string();
            for (const std::string& known : names)
              if (known == s.*member) return;
            f.fail("expected " + one_of(names));
          },
          [member](const S& s) { return nlohmann::json(s.*member); }, names};
}

template <class S>
std::set<std::string> names(const Section<S>& section) {
  std::set<std::string> out;
  for (const Key<S>& k : section) out.insert(k.name);
  return out;
}

/// How a reader names a key of mapping `f` in its messages: the file's key path
/// ("controllers[1].eta"), or the command line's flag ("--eta").
using KeyNaming = std::function<std::string(const std::string& key)>;

/// Reads the keys of `section` present in mapping `f` (and the required ones), in declaration
/// order, each named by `naming`; unknown keys are the caller's check (only_keys), as a
/// mapping may hold several parts.
template <class S>
void read(const Field& f, const Section<S>& section, S& s, const KeyNaming& naming) {
  for (const Key<S>& k : section)
    if (k.read && (k.required || f.has(k.name))) k.read(Field{f.node[k.name], naming(k.name), f.file}, s);
}

/// read() naming each key by its path in the file.
template <class S>
void read(const Field& f, const Section<S>& section, S& s) {
  read(f, section, s, [&f](const std::string& key) { return f.child(key).path; });
}

template <class S>
void write(const Section<S>& section, const S& s, nlohmann::json& out) {
  for (const Key<S>& k : section)
    if (k.write) out[k.name] = k.write(s);
}

template <class S>
nlohmann::json to_json(const Section<S>& section, const S& s) {
  nlohmann::json out = nlohmann::json::object();
  write(section, s, out);
  return out;
}

/// The section as Markdown table rows: key, default (from `defaults`), unit, meaning.
template <class S>
std::string doc_rows(const Section<S>& section, const S& defaults = S{}) {
  std::string rows;
  for (const Key<S>& k : section)
    rows += "| `" + k.name + "` | " +
            (k.required ? "required" : k.write ? "`" + k.write(defaults).dump() + "`" : "–") +
            " | " + k.unit + " | " + k.doc + " |\n";
  return rows;
}

}  // namespace twip::schema
