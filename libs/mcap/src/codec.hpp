#pragma once
// CRC32 (zlib's) and the chunk compressions: LZ4 frame format (liblz4's LZ4F API) and zstd.
#include "wire.hpp"

#include <mcap/records.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace mcap::detail {

/// zlib's crc32 continued from `crc` (0 to start) over `data` of any size.
uint32_t crc32_update(uint32_t crc, ByteSpan data) noexcept;
inline uint32_t crc32(ByteSpan data) noexcept { return crc32_update(0, data); }
/// The crc32 of A followed by B, from crc32(A), crc32(B) and B's length (zlib's crc32_combine):
/// a CRC already computed over a block need not be computed again.
uint32_t crc32_combine(uint32_t crc_a, uint32_t crc_b, uint64_t length_b) noexcept;

/// The compression named `name`. \throws Malformed for an unknown name.
Compression compression_named(const std::string& name);

/// Compresses chunks one after another as `c` at `level` (as in WriterOptions), keeping the
/// codec's context and its output buffer: a fresh zstd context per chunk costs its tables'
/// allocation and page faults every time, and a fresh output buffer its zero fill.
class Compressor {
 public:
  Compressor(Compression c, int level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  /// `data` compressed (a whole LZ4 or zstd frame), valid until the next call.
  /// \throws std::runtime_error when the codec fails (it does not for valid arguments).
  ByteSpan compress(ByteSpan data);

 private:
  struct Contexts;
  Compression c_;
  int level_;
  std::unique_ptr<Contexts> ctx_;
  Buffer out_;
};

/// The largest uncompressed size a chunk of `compressed_size` bytes may claim under `c`:
/// the codec's maximum expansion, never more than kMaxRecordBytes.
uint64_t max_uncompressed_size(Compression c, uint64_t compressed_size) noexcept;

/// Decompresses `data` (compressed as `c`), which must yield exactly `uncompressed_size`
/// bytes. \throws Malformed for a size beyond max_uncompressed_size, a corrupt stream or
/// a different length.
Buffer decompress(Compression c, ByteSpan data, uint64_t uncompressed_size);

}  // namespace mcap::detail
