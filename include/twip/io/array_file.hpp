#pragma once
/// @file Named numeric arrays for notebooks: NumPy .npz and MATLAB .mat v5 files.
///
/// `twip linearize/design --format npz|mat` write their JSON output as arrays through this:
/// arrays_from_json turns the JSON into named arrays (so the values are the JSON's to the
/// last bit), write_npz / write_mat write them (npz_writer.cpp, mat_writer.cpp).
#include <complex>
#include <cstdint>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace twip {

/// One array in C (row-major) order. Exactly one of the three data vectors is used, by `kind`;
/// its size is the product of `shape` (an empty shape is a scalar, one element).
struct NamedArray {
  enum class Kind { real, complex, text, integer };
  std::string name;
  Kind kind = Kind::real;
  std::vector<std::size_t> shape;
  std::vector<double> real;                   ///< Kind::real
  std::vector<std::complex<double>> complex;  ///< Kind::complex
  std::vector<std::string> text;              ///< Kind::text (UTF-8)
  std::vector<std::int64_t> integer;          ///< Kind::integer (ranks, counts)
};

/// The arrays of a command's JSON output: a matrix (rows of numbers) => shape (rows, cols); a
/// list of numbers or strings => 1-D; a number or bool (as 0/1) => scalar (an integer, such
/// as a rank, and a list of integers => int64); a string =>
/// 1-element text; keys ending in "eigenvalues" as [[re, im], ...] => complex 1-D (a real list,
/// like lyapunov.P_eigenvalues, stays real);
/// "states"/"inputs" => "state_names"/"input_names"; an object => its members as arrays named
/// parent_member. Nulls are left out. Throws std::invalid_argument for other shapes (a bug).
std::vector<NamedArray> arrays_from_json(const nlohmann::json& json);

/// The .npz archive (uncompressed zip of NAME.npy, .npy format 1.0: '<f8', '<c16', '<i8', '<U<n>'),
/// deterministic bytes (fixed entry dates).
std::string npz_bytes(const std::vector<NamedArray>& arrays);

/// Writes npz_bytes atomically. Throws InputError naming the path.
void write_npz(const std::vector<NamedArray>& arrays, const std::string& path);

/// Writes a MATLAB 5 .mat file (libmatio; real and complex doubles, text as cell arrays of
/// char rows), atomically. Throws InputError naming the path.
void write_mat(const std::vector<NamedArray>& arrays, const std::string& path);

/// "json", "npz", "mat": the formats of --format.
const std::vector<std::string>& array_file_formats();

}  // namespace twip
