// NumPy .npz: an uncompressed ("stored") zip of .npy files, format 1.0 (numpy's
// doc/neps/nep-0001-npy-format.rst). Little-endian throughout, as both formats require.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include <zlib.h>

#include "twip/io/array_file.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip {
namespace {

void put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>((v >> 8) & 0xff);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}
void put_double(std::string& out, double x) {
  std::uint64_t bits;
  static_assert(sizeof bits == sizeof x);
  std::memcpy(&bits, &x, sizeof x);
  put32(out, static_cast<std::uint32_t>(bits));
  put32(out, static_cast<std::uint32_t>(bits >> 32));
}

/// UTF-8 => code points (numpy's '<U' is UTF-32). Input is twip's own names (valid UTF-8).
std::u32string utf32(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int extra = c < 0x80 ? 0 : c < 0xe0 ? 1 : c < 0xf0 ? 2 : 3;
    char32_t cp = extra == 0 ? c : c & (0x3f >> extra);
    for (int k = 1; k <= extra && i + k < text.size(); ++k) cp = (cp << 6) | (text[i + k] & 0x3f);
    out += cp;
    i += 1 + extra;
  }
  return out;
}

/// Code points per element of a text array: the longest text (at least 1: no '<U0').
std::size_t text_width(const NamedArray& a) {
  std::size_t longest = 1;
  for (const std::string& t : a.text) longest = std::max(longest, utf32(t).size());
  return longest;
}

/// "'<f8'", "'<c16'", "'<i8'", "'<U<n>'".
std::string descr(const NamedArray& a) {
  if (a.kind == NamedArray::Kind::real) return "'<f8'";
  if (a.kind == NamedArray::Kind::complex) return "'<c16'";
  if (a.kind == NamedArray::Kind::integer) return "'<i8'";
  return "'<U" + std::to_string(text_width(a)) + "'";
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t d : shape) text += std::to_string(d) + ",";
  if (shape.size() > 1) text.pop_back();  // (6,) for one axis, (6,6) for two, () for none
  return text + ")";
}

void put_data(std::string& out, const NamedArray& a) {
  for (double x : a.real) put_double(out, x);
  for (const std::int64_t i : a.integer) {
    const auto bits = static_cast<std::uint64_t>(i);  // two's complement, little-endian
    put32(out, static_cast<std::uint32_t>(bits));
    put32(out, static_cast<std::uint32_t>(bits >> 32));
  }
  for (const std::complex<double>& z : a.complex) put_double(out, z.real()), put_double(out, z.imag());
  const std::size_t width = text_width(a);
  for (const std::string& t : a.text) {
    std::u32string cps = utf32(t);
    cps.resize(width, U'\0');
    for (char32_t cp : cps) put32(out, cp);
  }
}

/// The .npy file: magic, version 1.0, the header dict padded with spaces to a multiple of 64
/// bytes (numpy's alignment) ending in '\n', then the data in C order.
std::string npy_bytes(const NamedArray& a) {
  std::string header = "{'descr': " + descr(a) + ", 'fortran_order': False, 'shape': " +
                       shape_text(a.shape) + ", }";
  const std::size_t prefix = 10;  // magic (6) + version (2) + header length (2)
  header.append(63 - (prefix + header.size()) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  put16(out, static_cast<std::uint32_t>(header.size()));
  out += header;
  put_data(out, a);
  return out;
}

constexpr std::uint32_t kDosDate = (0 << 9) | (1 << 5) | 1;  // 1980-01-01: fixed, so bytes repeat

/// The fields local and central headers share: version 2.0, no flags, stored, date, CRC, sizes.
void put_entry_fields(std::string& out, std::uint32_t crc, std::uint32_t size, std::size_t name_size) {
  put16(out, 20);
  put16(out, 0);
  put16(out, 0);
  put16(out, 0);
  put16(out, kDosDate);
  put32(out, crc);
  put32(out, size);
  put32(out, size);
  put16(out, static_cast<std::uint32_t>(name_size));
  put16(out, 0);
}

}  // namespace

std::string npz_bytes(const std::vector<NamedArray>& arrays) {
  std::string zip, directory;
  for (const NamedArray& a : arrays) {
    const std::string name = a.name + ".npy", data = npy_bytes(a);
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
    const auto size = static_cast<std::uint32_t>(data.size()), offset = static_cast<std::uint32_t>(zip.size());
    put32(zip, 0x04034b50);
    put_entry_fields(zip, crc, size, name.size());
    zip += name + data;
    put32(directory, 0x02014b50);
    put16(directory, 20);  // made by: version 2.0
    put_entry_fields(directory, crc, size, name.size());
    put16(directory, 0);  // comment length
    put16(directory, 0);  // disk
    put16(directory, 0);  // internal attributes
    put32(directory, 0);  // external attributes
    put32(directory, offset);
    directory += name;
  }
  const auto directory_offset = static_cast<std::uint32_t>(zip.size());
  zip += directory;
  put32(zip, 0x06054b50);
  put16(zip, 0);
  put16(zip, 0);
  put16(zip, static_cast<std::uint32_t>(arrays.size()));
  put16(zip, static_cast<std::uint32_t>(arrays.size()));
  put32(zip, static_cast<std::uint32_t>(directory.size()));
  put32(zip, directory_offset);
  put16(zip, 0);
  return zip;
}

void write_npz(const std::vector<NamedArray>& arrays, const std::string& path) {
  write_file_atomically(path, npz_bytes(arrays));
}

}  // namespace twip
