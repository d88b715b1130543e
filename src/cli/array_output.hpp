#pragma once
// --format json|npz|mat and -o of `twip linearize` and `twip design` (twip/io/array_file.hpp).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.hpp"

namespace twip::cli {


/// Refuses a bad --format, and npz/mat without -o (binary data is no terminal output). Call
/// before the work, so bad flags fail at once.
void check_array_output(const Args& args);

/// json: prints `out` (compact with --json, else indented) or writes it to -o; npz/mat: writes
/// arrays_from_json(out) to -o. Files are written atomically.
void write_array_output(const Args& args, const nlohmann::json& out);

}  // namespace twip::cli
