// MATLAB 5 .mat files through libmatio (Debian's libmatio-dev). MATLAB stores matrices in
// column-major order: NamedArray's C order is transposed on the way in.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include <matio.h>

#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/io/array_file.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip {
namespace {

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarDeleter>;

/// MATLAB dims: a scalar 1x1, a vector a column (n x 1), a matrix as it is.
std::vector<std::size_t> mat_dims(const std::vector<std::size_t>& shape) {
  if (shape.empty()) return {1, 1};
  if (shape.size() == 1) return {shape[0], 1};
  return shape;
}

/// C order => column-major (only 2-D arrays differ).
template <class T>
std::vector<T> column_major(const std::vector<T>& values, const std::vector<std::size_t>& shape) {
  if (shape.size() != 2) return values;
  std::vector<T> out(values.size());
  for (std::size_t i = 0; i < shape[0]; ++i)
    for (std::size_t j = 0; j < shape[1]; ++j) out[j * shape[0] + i] = values[i * shape[1] + j];
  return out;
}

Var char_row(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return Var(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0));
}

Var variable(const NamedArray& a) {
  std::vector<std::size_t> dims = mat_dims(a.shape);
  if (a.kind == NamedArray::Kind::real) {
    std::vector<double> data = column_major(a.real, a.shape);
    return Var(Mat_VarCreate(a.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims.data(), data.data(), 0));
  }
  if (a.kind == NamedArray::Kind::integer) {
    std::vector<std::int64_t> data = column_major(a.integer, a.shape);
    return Var(Mat_VarCreate(a.name.c_str(), MAT_C_INT64, MAT_T_INT64, 2, dims.data(),
                             data.data(), 0));
  }
  if (a.kind == NamedArray::Kind::complex) {
    std::vector<double> re, im;
    for (const std::complex<double>& z : column_major(a.complex, a.shape)) re.push_back(z.real()), im.push_back(z.imag());
    mat_complex_split_t split{re.data(), im.data()};
    return Var(Mat_VarCreate(a.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims.data(), &split, MAT_F_COMPLEX));
  }
  if (a.shape.empty()) return char_row(a.name.c_str(), a.text.front());
  Var cell(Mat_VarCreate(a.name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims.data(), nullptr, 0));
  for (std::size_t i = 0; i < a.text.size(); ++i)  // the cell takes ownership of its elements
    Mat_VarSetCell(cell.get(), static_cast<int>(i), char_row(nullptr, a.text[i]).release());
  return cell;
}

/// matio writes to a path: a private temporary file, read back and committed atomically.
std::string mat_file_bytes(const std::vector<NamedArray>& arrays, const std::string& path) {
  std::string temp = (std::filesystem::temp_directory_path() / "twip-mat-XXXXXX").string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw input_error(path, "file", path, "cannot create a temporary file for the .mat");
  ::close(fd);
  struct Remove {
    std::string path;
    ~Remove() { std::remove(path.c_str()); }
  } remove_temp{temp};
  // A fixed header text (matio's default carries the time): the same input, the same bytes.
  mat_t* mat = Mat_CreateVer(temp.c_str(), "MATLAB 5.0 MAT-file, written by twip", MAT_FT_MAT5);
  if (!mat) throw input_error(path, "file", path, "libmatio could not create the .mat file");
  bool ok = true;
  for (const NamedArray& a : arrays) {
    Var v = variable(a);
    ok = ok && v && Mat_VarWrite(mat, v.get(), MAT_COMPRESSION_NONE) == 0;
  }
  Mat_Close(mat);
  if (!ok) throw input_error(path, "file", path, "libmatio could not write a variable");
  return read_input_file(temp, kOutputFile);
}

}  // namespace

void write_mat(const std::vector<NamedArray>& arrays, const std::string& path) {
  write_file_atomically(path, mat_file_bytes(arrays, path));
}

}  // namespace twip
