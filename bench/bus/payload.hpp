#pragma once
/// \file Benchmark payloads: msk::wire::MeshPart samples of a chosen serialized size.
#include <wire/types.hpp>

#include <cstddef>
#include <cstdint>

namespace bench {

/// Size in bytes of `mesh` as plain CDR (XCDR1), without the 4-byte encapsulation header.
size_t cdr_size(const msk::wire::MeshPart& mesh);

/// A mesh whose serialized payload is `target_bytes` (rounded down to a multiple of 4;
/// at least the size of an empty mesh). The sequence number travels in `revision`.
msk::wire::MeshPart mesh_of_size(size_t target_bytes);

/// A mesh of `vertex_count` vertices (3 floats each), as a model mesh would be.
msk::wire::MeshPart mesh_of_vertices(size_t vertex_count);

}  // namespace bench
