// The shared part of the VTK XML PolyData writers (see vtp_encode.hpp).
#include "vtp_encode.hpp"

#include "base64.hpp"
#include "mesh_text.hpp"
#include "zlib_blocks.hpp"

#include <bit>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

namespace msk::io::meshio {

namespace {

// An array's binary form: the size or compression header, and the (compressed) data.
struct Encoded {
  std::vector<std::byte> header;
  std::vector<std::byte> data;
};

std::size_t base64_size(std::size_t n) { return (n + 2) / 3 * 4; }

[[noreturn]] void too_large(const OutArray& a) {
  throw std::invalid_argument("write_vtp: array '" + a.name + "' exceeds 4 GiB; use UInt64 headers");
}

Encoded encode(const OutArray& a, const VtpWriteOptions& o) {
  Encoded e;
  if (o.compress) {
    ZlibBlockWriter zw(o.zlib_level, o.block_size);
    a.emit(zw);
    zw.finish();
    e.header = zw.header(o.header_uint64);
    e.data = zw.take_compressed();
    return e;
  }
  if (!o.header_uint64 && a.bytes > std::numeric_limits<uint32_t>::max()) too_large(a);
  e.header.resize(o.header_uint64 ? 8 : 4);
  const auto n32 = static_cast<uint32_t>(a.bytes);
  std::memcpy(e.header.data(), o.header_uint64 ? static_cast<const void*>(&a.bytes) : &n32, e.header.size());
  VectorSink sink(e.data);
  e.data.reserve(a.bytes);
  a.emit(sink);
  return e;
}

std::string base64_of(const Encoded& e) {
  std::string s;
  base64_encode(e.header, s);
  base64_encode(e.data, s);
  return s;
}

std::string file_head(const OutPiece& piece, const VtpWriteOptions& o) {
  const char* order = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" ";
  xml += o.header_uint64 ? "version=\"1.0\" header_type=\"UInt64\"" : "version=\"0.1\"";
  xml += std::string(" byte_order=\"") + order + "\"";
  if (o.compress) xml += " compressor=\"vtkZLibDataCompressor\"";
  xml += ">\n  <PolyData>\n    <Piece NumberOfPoints=\"" + std::to_string(piece.points) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(piece.lines) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(piece.polys) + "\">\n";
  return xml;
}

// Writes the appended data of every array, in section order.
void write_appended(ByteSink& sink, const std::vector<const OutArray*>& arrays, const std::vector<Encoded>& encoded,
                    bool streaming, const VtpWriteOptions& o) {
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    if (streaming) {
      const auto n32 = static_cast<uint32_t>(arrays[i]->bytes);
      if (o.header_uint64)
        sink.write(&arrays[i]->bytes, 8);
      else
        sink.write(&n32, 4);
      arrays[i]->emit(sink);
    } else if (o.encoding == VtpEncoding::appended_raw) {
      sink.write(encoded[i].header.data(), encoded[i].header.size());
      sink.write(encoded[i].data.data(), encoded[i].data.size());
    } else {
      sink.write(base64_of(encoded[i]));
    }
  }
}

}  // namespace

void check_write_options(const VtpWriteOptions& o, const char* where) {
  check_length_unit(o.length_unit_m, where);
  if (o.block_size == 0) throw std::invalid_argument(std::string(where) + ": block_size must be > 0");
  if (o.zlib_level < -1 || o.zlib_level > 9)
    throw std::invalid_argument(std::string(where) + ": zlib_level must be -1…9");
}

void check_data_arrays(const std::vector<DataArray>& arrays, uint64_t tuples, const char* kind, const char* where) {
  std::set<std::string> names;
  const std::string w(where);
  for (const DataArray& d : arrays) {
    if (d.name.empty()) throw std::invalid_argument(w + ": a " + kind + " array has no name");
    if (!names.insert(d.name).second)
      throw std::invalid_argument(w + ": two " + kind + " arrays are named '" + d.name + "'");
    if (d.components < 1 || d.values.size() != tuples * static_cast<uint64_t>(d.components))
      throw std::invalid_argument(w + ": " + kind + " array '" + d.name + "' has " + std::to_string(d.values.size()) +
                                  " values, expected " + std::to_string(tuples) + " x " + std::to_string(d.components));
  }
}

std::vector<OutArray> data_arrays(const std::vector<DataArray>& arrays) {
  std::vector<OutArray> out;
  for (const DataArray& d : arrays)
    out.push_back({d.name, "Float64", d.components, d.values.size() * 8,
                   [&d](ByteSink& s) { s.write(d.values.data(), d.values.size() * 8); }});
  return out;
}

OutArray points_array(const geometry::VertexMatrix& v, const VtpWriteOptions& o) {
  const auto nv = static_cast<std::size_t>(v.size());
  const double inv = 1.0 / o.length_unit_m;
  if (o.point_precision == PointPrecision::float32)
    return {"Points", "Float32", 3, nv * 4, [&v, nv, inv](ByteSink& s) {
              emit_converted<float>(s, nv, [&](std::size_t i) { return v.data()[i] * inv; });
            }};
  if (o.length_unit_m == 1.0)
    return {"Points", "Float64", 3, nv * 8, [&v, nv](ByteSink& s) { s.write(v.data(), nv * 8); }};
  return {"Points", "Float64", 3, nv * 8, [&v, nv, inv](ByteSink& s) {
            emit_converted<double>(s, nv, [&](std::size_t i) { return v.data()[i] * inv; });
          }};
}

void write_piece(ByteSink& sink, const OutPiece& piece, const VtpWriteOptions& o) {
  std::vector<const OutArray*> arrays;
  for (const OutSection& s : piece.sections)
    for (const OutArray& a : s.arrays) arrays.push_back(&a);
  const std::size_t w = o.header_uint64 ? 8 : 4;
  // Streaming raw uncompressed data needs no encoding pass; everything else is encoded first.
  const bool streaming = !o.compress && o.encoding == VtpEncoding::appended_raw;
  std::vector<Encoded> encoded;
  if (!streaming) {
    encoded.reserve(arrays.size());
    for (const OutArray* a : arrays) encoded.push_back(encode(*a, o));
  } else if (!o.header_uint64) {
    for (const OutArray* a : arrays)
      if (a->bytes > std::numeric_limits<uint32_t>::max()) too_large(*a);
  }
  std::string xml = file_head(piece, o);
  uint64_t offset = 0;
  std::size_t next = 0;
  for (const OutSection& s : piece.sections) {
    if (s.arrays.empty()) continue;
    xml += std::string("      <") + s.tag + ">\n";
    for (const OutArray& a : s.arrays) {
      xml += "        <DataArray type=\"" + std::string(a.type) + "\" Name=\"" + escape_xml(a.name) +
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
    }
    xml += std::string("      </") + s.tag + ">\n";
  }
  xml += "    </Piece>\n  </PolyData>\n";
  if (o.encoding == VtpEncoding::inline_base64) {
    sink.write(xml + "</VTKFile>\n");
    return;
  }
  xml += o.encoding == VtpEncoding::appended_raw ? "  <AppendedData encoding=\"raw\">\n   _"
                                                 : "  <AppendedData encoding=\"base64\">\n   _";
  sink.write(xml);
  write_appended(sink, arrays, encoded, streaming, o);
  sink.write("\n  </AppendedData>\n</VTKFile>\n");
}

}  // namespace msk::io::meshio
