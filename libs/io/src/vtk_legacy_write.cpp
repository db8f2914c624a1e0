// Legacy VTK 3.0 PolyData writer (ASCII or big-endian BINARY).
#include <io/vtk_legacy.hpp>
#include "file_write.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace msk::io {
namespace {

class Writer {
 public:
  explicit Writer(const VtkWriteOptions& options) : o_(options) {}

  void text(std::string_view s) { out_.append(s); }

  /// One value: big-endian float/double, or its shortest round-trip decimal form.
  void real(double v, bool last_of_tuple) {
    if (o_.binary) {
      if (o_.single_precision)
        big_endian(std::bit_cast<uint32_t>(static_cast<float>(v)));
      else
        big_endian(std::bit_cast<uint64_t>(v));
      return;
    }
    char buffer[64];
    const auto r = o_.single_precision ? std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(v))
                                       : std::to_chars(buffer, buffer + sizeof buffer, v);
    out_.append(buffer, r.ptr);
    out_ += last_of_tuple ? '\n' : ' ';
  }

  void index(int32_t v, bool last_of_tuple) {
    if (o_.binary) {
      big_endian(static_cast<uint32_t>(v));
      return;
    }
    out_ += std::to_string(v);
    out_ += last_of_tuple ? '\n' : ' ';
  }

  /// Ends a block of values (binary blocks are followed by a newline, as VTK writes them).
  void end_block() {
    if (o_.binary) out_ += '\n';
  }

  const char* real_type() const { return o_.single_precision ? "float" : "double"; }

  std::vector<std::byte> bytes() const {
    std::vector<std::byte> b(out_.size());
    std::memcpy(b.data(), out_.data(), out_.size());
    return b;
  }

 private:
  template <class U>
  void big_endian(U v) {
    for (int shift = static_cast<int>(8 * sizeof(U)) - 8; shift >= 0; shift -= 8)
      out_ += static_cast<char>((v >> shift) & 0xff);
  }

  const VtkWriteOptions& o_;
  std::string out_;
};

/// An array name as one token, with blanks, '%' and non-printable bytes %XX-escaped.
std::string encode_name(const std::string& name) {
  static constexpr char digits[] = "0123456789ABCDEF";
  std::string out;
  for (char ch : name) {
    const auto u = static_cast<unsigned char>(ch);
    if (u <= ' ' || u >= 0x7f || ch == '%') {
      out += '%';
      out += digits[u >> 4];
      out += digits[u & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

void check_arrays(const std::vector<DataArray>& arrays, Eigen::Index tuples, const char* where) {
  for (const DataArray& a : arrays) {
    if (a.name.empty()) throw std::invalid_argument(std::string("write_vtk_legacy: a ") + where + " array has no name");
    if (a.components < 1 || a.values.size() != static_cast<size_t>(a.components) * static_cast<size_t>(tuples))
      throw std::invalid_argument("write_vtk_legacy: " + std::string(where) + " array '" + a.name + "' has " +
                                  std::to_string(a.values.size()) + " values, expected " +
                                  std::to_string(a.components) + " x " + std::to_string(tuples));
  }
}

void write_field(Writer& w, const char* section, const std::vector<DataArray>& arrays, Eigen::Index tuples) {
  if (arrays.empty()) return;
  w.text(std::string(section) + " " + std::to_string(tuples) + "\nFIELD FieldData " + std::to_string(arrays.size()) +
         "\n");
  for (const DataArray& a : arrays) {
    w.text(encode_name(a.name) + " " + std::to_string(a.components) + " " + std::to_string(tuples) + " " +
           w.real_type() + "\n");
    for (size_t i = 0; i < a.values.size(); ++i)
      w.real(a.values[i], (i + 1) % static_cast<size_t>(a.components) == 0);
    w.end_block();
  }
}

}  // namespace

std::vector<std::byte> format_vtk_legacy(const PolyData& data, const VtkWriteOptions& options) {
  data.mesh.check();
  if (!std::isfinite(options.length_unit_m) || !(options.length_unit_m > 0))
    throw std::invalid_argument("write_vtk_legacy: length_unit_m must be positive and finite");
  const auto& m = data.mesh;
  check_arrays(data.point_data, m.vertex_count(), "point");
  check_arrays(data.cell_data, m.triangle_count(), "cell");

  std::string title = options.title.substr(0, 255);
  for (char& ch : title)
    if (ch == '\n' || ch == '\r') ch = ' ';
  Writer w(options);
  w.text("# vtk DataFile Version 3.0\n" + title + "\n" + (options.binary ? "BINARY\n" : "ASCII\n") +
         "DATASET POLYDATA\n");
  w.text("POINTS " + std::to_string(m.vertex_count()) + " " + w.real_type() + "\n");
  for (Eigen::Index i = 0; i < m.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) w.real(m.vertices(i, k) / options.length_unit_m, k == 2);
  w.end_block();
  w.text("POLYGONS " + std::to_string(m.triangle_count()) + " " + std::to_string(4 * m.triangle_count()) + "\n");
  for (Eigen::Index i = 0; i < m.triangle_count(); ++i) {
    w.index(3, false);
    for (int k = 0; k < 3; ++k) w.index(m.triangles(i, k), k == 2);
  }
  w.end_block();
  write_field(w, "POINT_DATA", data.point_data, m.vertex_count());
  write_field(w, "CELL_DATA", data.cell_data, m.triangle_count());
  return w.bytes();
}

void write_vtk_legacy(const std::filesystem::path& path, const PolyData& data, const VtkWriteOptions& options) {
  const std::vector<std::byte> bytes = format_vtk_legacy(data, options);
  detail::write_file(path, {reinterpret_cast<const char*>(bytes.data()), bytes.size()});
}

}  // namespace msk::io
