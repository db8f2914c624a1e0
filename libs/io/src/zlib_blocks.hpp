#pragma once
// VTK's vtkZLibDataCompressor layout: a header of header-width integers
//   [nblocks][block size][last block size, 0 when full][compressed size of each block]
// followed by the zlib streams of the blocks, each the compression of `block size` bytes
// (the last one of `last block size` bytes when that is not 0).
#include "mesh_bytes.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace msk::io::meshio {

/// A malformed compressed array; `offset` is relative to the start of its header.
class ZlibBlockError : public std::runtime_error {
 public:
  ZlibBlockError(std::size_t offset, const std::string& reason) : std::runtime_error(reason), offset(offset) {}
  std::size_t offset;
};

/// Decompresses the array whose header starts at data[0] and checks it holds exactly
/// `expected_bytes`. Every size is checked before it is used: the header and the
/// compressed blocks must lie within `data`, and a block may not claim more bytes than
/// zlib can expand its compressed size to. Returns the bytes and sets `consumed` to the
/// header and block bytes read. Throws ZlibBlockError.
std::vector<std::byte> inflate_blocks(Bytes data, bool header64, bool big_endian, uint64_t expected_bytes,
                                      std::size_t& consumed);

/// Collects bytes and compresses them block by block (a ByteSink for array emitters).
class ZlibBlockWriter final : public ByteSink {
 public:
  /// `level` as zlib's (1…9, -1 default); `block_size` > 0.
  ZlibBlockWriter(int level, std::size_t block_size);
  void write(const void* data, std::size_t n) override;
  /// Compresses the last partial block; call once, after the last write.
  void finish();
  /// The header in native byte order: nblocks, block size, last block size, compressed
  /// block sizes, each 8 (header64) or 4 bytes. Throws std::invalid_argument when a value
  /// does not fit 4 bytes.
  std::vector<std::byte> header(bool header64) const;
  /// The compressed blocks, moved out (call once, after header()).
  std::vector<std::byte> take_compressed() { return std::move(compressed_); }

 private:
  void compress_block(const std::byte* p, std::size_t n);

  int level_;
  std::size_t block_size_;
  std::vector<std::byte> pending_;
  std::vector<std::byte> compressed_;
  std::vector<uint64_t> block_sizes_;
  uint64_t total_ = 0;
};

}  // namespace msk::io::meshio
