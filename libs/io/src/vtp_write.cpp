// VTK XML PolyData writer: one Piece of triangles with point and cell data, binary data
// appended (raw or base64) or inline (base64), optionally in zlib blocks.
#include <io/vtp.hpp>

#include "base64.hpp"
#include "mesh_bytes.hpp"
#include "mesh_text.hpp"
#include "zlib_blocks.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <type_traits>

namespace msk::io {

namespace {

using meshio::ByteSink;

// One array to write: its XML description and a function writing its raw bytes.
struct OutArray {
  std::string name;
  const char* type;
  int components;
  uint64_t bytes;
  std::function<void(ByteSink&)> emit;
};

// An array's binary form: the size or compression header, and the (compressed) data.
struct Encoded {
  std::vector<std::byte> header;
  std::vector<std::byte> data;
};

std::size_t base64_size(std::size_t n) { return (n + 2) / 3 * 4; }

// Writes n values produced by value(i), converted to T, in chunks.
template <class T, class F>
void emit_converted(ByteSink& sink, std::size_t n, F value) {
  constexpr std::size_t chunk = 8192;
  T buf[chunk];
  for (std::size_t i = 0; i < n; i += chunk) {
    const std::size_t m = std::min(chunk, n - i);
    for (std::size_t k = 0; k < m; ++k) {
      if constexpr (std::is_same_v<T, float>)
        buf[k] = meshio::narrow_float(value(i + k));
      else
        buf[k] = static_cast<T>(value(i + k));
    }
    sink.write(buf, m * sizeof(T));
  }
}

void check_data(const std::vector<DataArray>& arrays, Eigen::Index tuples, const char* kind) {
  std::set<std::string> names;
  for (const DataArray& d : arrays) {
    if (d.name.empty()) throw std::invalid_argument(std::string("write_vtp: a ") + kind + " array has no name");
    if (!names.insert(d.name).second)
      throw std::invalid_argument(std::string("write_vtp: two ") + kind + " arrays are named '" + d.name + "'");
    if (d.components < 1 ||
        d.values.size() != static_cast<std::size_t>(tuples) * static_cast<std::size_t>(d.components))
      throw std::invalid_argument(std::string("write_vtp: ") + kind + " array '" + d.name + "' has " +
                                  std::to_string(d.values.size()) + " values, expected " + std::to_string(tuples) +
                                  " x " + std::to_string(d.components));
  }
}

void check(const PolyData& data, const VtpWriteOptions& o) {
  meshio::check_length_unit(o.length_unit_m, "write_vtp");
  if (o.block_size == 0) throw std::invalid_argument("write_vtp: block_size must be > 0");
  if (o.zlib_level < -1 || o.zlib_level > 9) throw std::invalid_argument("write_vtp: zlib_level must be -1…9");
  data.mesh.check();
  check_data(data.point_data, data.mesh.vertex_count(), "point");
  check_data(data.cell_data, data.mesh.triangle_count(), "cell");
}

std::vector<OutArray> arrays_of(const PolyData& data, const VtpWriteOptions& o) {
  std::vector<OutArray> out;
  for (const auto* section : {&data.point_data, &data.cell_data})
    for (const DataArray& d : *section)
      out.push_back({d.name, "Float64", d.components, d.values.size() * 8,
                     [&d](ByteSink& s) { s.write(d.values.data(), d.values.size() * 8); }});
  const auto& v = data.mesh.vertices;
  const auto nv = static_cast<std::size_t>(v.size());
  const double inv = 1.0 / o.length_unit_m;
  if (o.point_precision == PointPrecision::float32) {
    out.push_back({"Points", "Float32", 3, nv * 4, [&v, nv, inv](ByteSink& s) {
                     emit_converted<float>(s, nv, [&](std::size_t i) { return v.data()[i] * inv; });
                   }});
  } else if (o.length_unit_m == 1.0) {
    out.push_back({"Points", "Float64", 3, nv * 8, [&v, nv](ByteSink& s) { s.write(v.data(), nv * 8); }});
  } else {
    out.push_back({"Points", "Float64", 3, nv * 8, [&v, nv, inv](ByteSink& s) {
                     emit_converted<double>(s, nv, [&](std::size_t i) { return v.data()[i] * inv; });
                   }});
  }
  const auto& t = data.mesh.triangles;
  const auto nt = static_cast<std::size_t>(t.rows());
  out.push_back({"connectivity", "Int32", 1, nt * 12, [&t, nt](ByteSink& s) { s.write(t.data(), nt * 12); }});
  if (3 * nt <= static_cast<std::size_t>(std::numeric_limits<int32_t>::max()))
    out.push_back({"offsets", "Int32", 1, nt * 4,
                   [nt](ByteSink& s) { emit_converted<int32_t>(s, nt, [](std::size_t i) { return 3 * (i + 1); }); }});
  else
    out.push_back({"offsets", "Int64", 1, nt * 8,
                   [nt](ByteSink& s) { emit_converted<int64_t>(s, nt, [](std::size_t i) { return 3 * (i + 1); }); }});
  return out;
}

Encoded encode(const OutArray& a, const VtpWriteOptions& o) {
  Encoded e;
  if (o.compress) {
    meshio::ZlibBlockWriter zw(o.zlib_level, o.block_size);
    a.emit(zw);
    zw.finish();
    e.header = zw.header(o.header_uint64);
    e.data = zw.take_compressed();
    return e;
  }
  if (!o.header_uint64 && a.bytes > std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument("write_vtp: array '" + a.name + "' exceeds 4 GiB; use UInt64 headers");
  e.header.resize(o.header_uint64 ? 8 : 4);
  const auto n32 = static_cast<uint32_t>(a.bytes);
  std::memcpy(e.header.data(), o.header_uint64 ? static_cast<const void*>(&a.bytes) : &n32, e.header.size());
  meshio::VectorSink sink(e.data);
  e.data.reserve(a.bytes);
  a.emit(sink);
  return e;
}

std::string base64_of(const Encoded& e) {
  std::string s;
  meshio::base64_encode(e.header, s);
  meshio::base64_encode(e.data, s);
  return s;
}

// Writes the file; `data` and `o` are already checked.
void write_all(ByteSink& sink, const PolyData& data, const VtpWriteOptions& o) {
  const std::vector<OutArray> arrays = arrays_of(data, o);
  const std::size_t w = o.header_uint64 ? 8 : 4;
  // Streaming raw uncompressed data needs no encoding pass; everything else is encoded first.
  const bool streaming = !o.compress && o.encoding == VtpEncoding::appended_raw;
  std::vector<Encoded> encoded;
  if (!streaming) {
    encoded.reserve(arrays.size());
    for (const OutArray& a : arrays) encoded.push_back(encode(a, o));
  } else if (!o.header_uint64) {
    for (const OutArray& a : arrays)
      if (a.bytes > std::numeric_limits<uint32_t>::max())
        throw std::invalid_argument("write_vtp: array '" + a.name + "' exceeds 4 GiB; use UInt64 headers");
  }
  const char* order = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" ";
  xml += o.header_uint64 ? "version=\"1.0\" header_type=\"UInt64\"" : "version=\"0.1\"";
  xml += std::string(" byte_order=\"") + order + "\"";
  if (o.compress) xml += " compressor=\"vtkZLibDataCompressor\"";
  xml += ">\n  <PolyData>\n    <Piece NumberOfPoints=\"" + std::to_string(data.mesh.vertex_count()) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(data.mesh.triangle_count()) + "\">\n";
  uint64_t offset = 0;
  std::size_t next = 0;
  const auto array_xml = [&](const char* indent) {
    const OutArray& a = arrays[next];
    xml += std::string(indent) + "<DataArray type=\"" + a.type + "\" Name=\"" + meshio::escape_xml(a.name) +
           "\" NumberOfComponents=\"" + std::to_string(a.components) + "\" format=\"";
    if (o.encoding == VtpEncoding::inline_base64) {
      xml += "binary\">" + base64_of(encoded[next]) + "</DataArray>\n";
    } else {
      xml += "appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
      if (streaming)
        offset += w + a.bytes;
      else if (o.encoding == VtpEncoding::appended_raw)
        offset += encoded[next].header.size() + encoded[next].data.size();
      else
        offset += base64_size(encoded[next].header.size()) + base64_size(encoded[next].data.size());
    }
    ++next;
  };
  const auto section = [&](const char* tag, std::size_t count) {
    if (count == 0) return;
    xml += std::string("      <") + tag + ">\n";
    for (std::size_t i = 0; i < count; ++i) array_xml("        ");
    xml += std::string("      </") + tag + ">\n";
  };
  section("PointData", data.point_data.size());
  section("CellData", data.cell_data.size());
  section("Points", 1);
  section("Polys", 2);
  xml += "    </Piece>\n  </PolyData>\n";
  if (o.encoding == VtpEncoding::inline_base64) {
    sink.write(xml + "</VTKFile>\n");
    return;
  }
  xml += o.encoding == VtpEncoding::appended_raw ? "  <AppendedData encoding=\"raw\">\n   _"
                                                 : "  <AppendedData encoding=\"base64\">\n   _";
  sink.write(xml);
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    if (streaming) {
      const auto n32 = static_cast<uint32_t>(arrays[i].bytes);
      if (o.header_uint64)
        sink.write(&arrays[i].bytes, 8);
      else
        sink.write(&n32, 4);
      arrays[i].emit(sink);
    } else if (o.encoding == VtpEncoding::appended_raw) {
      sink.write(encoded[i].header.data(), encoded[i].header.size());
      sink.write(encoded[i].data.data(), encoded[i].data.size());
    } else {
      sink.write(base64_of(encoded[i]));
    }
  }
  sink.write("\n  </AppendedData>\n</VTKFile>\n");
}

}  // namespace

std::vector<std::byte> encode_vtp(const PolyData& data, const VtpWriteOptions& options) {
  std::vector<std::byte> out;
  meshio::VectorSink sink(out);
  check(data, options);
  write_all(sink, data, options);
  return out;
}

void write_vtp(const std::filesystem::path& path, const PolyData& data, const VtpWriteOptions& options) {
  check(data, options);  // before the file is created
  meshio::FileSink sink(path);
  write_all(sink, data, options);
  sink.close();
}

}  // namespace msk::io
