#include "payload.hpp"

namespace bench {
namespace {

/// Rounds `offset` up to a multiple of 4 (the alignment of every CDR field of MeshPart).
size_t align4(size_t offset) { return (offset + 3) & ~size_t{3}; }

/// Adds a CDR string (length, characters, NUL) at `offset`.
size_t add_string(size_t offset, const std::string& s) { return align4(offset) + 4 + s.size() + 1; }

/// An empty mesh with short keys, the base of every payload.
msk::wire::MeshPart empty_mesh() {
  msk::wire::MeshPart m;
  m.subject = "bench";
  m.part = "ping";
  m.kind = msk::wire::PartKind::PART_BONE;
  return m;
}

}  // namespace

size_t cdr_size(const msk::wire::MeshPart& mesh) {
  size_t off = 0;
  off = add_string(off, mesh.subject);
  off = add_string(off, mesh.part);
  off = align4(off) + 4;  // revision
  off = align4(off) + 4;  // kind (enum, 32 bits)
  off = add_string(off, mesh.region);
  off = align4(off) + 4 + 4 * mesh.vertices.size();
  off = align4(off) + 4 + 4 * mesh.triangles.size();
  return off;
}

msk::wire::MeshPart mesh_of_size(size_t target_bytes) {
  msk::wire::MeshPart m = empty_mesh();
  const size_t base = cdr_size(m);
  const size_t floats = target_bytes > base ? (target_bytes - base) / 4 : 0;
  m.vertices.resize(floats);
  for (size_t i = 0; i < floats; ++i) m.vertices[i] = static_cast<float>(i % 1000) * 0.001f;
  return m;
}

msk::wire::MeshPart mesh_of_vertices(size_t vertex_count) {
  msk::wire::MeshPart m = empty_mesh();
  m.part = "mesh";
  m.vertices.resize(vertex_count * 3);
  for (size_t i = 0; i < m.vertices.size(); ++i) m.vertices[i] = static_cast<float>(i % 1000) * 0.001f;
  return m;
}

}  // namespace bench
