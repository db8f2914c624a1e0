#include "zlib_blocks.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>

namespace msk::io::meshio {

namespace {

// deflate cannot expand data by more than about 1032:1; a block claiming more than this
// many bytes per compressed byte (plus a small constant) cannot be genuine.
constexpr uint64_t max_inflate_ratio = 1032;
constexpr uint64_t inflate_slack = 64;

uint64_t read_word(Bytes data, std::size_t pos, bool header64, bool big_endian) {
  return header64 ? load<uint64_t>(data.data() + pos, big_endian) : load<uint32_t>(data.data() + pos, big_endian);
}

}  // namespace

std::vector<std::byte> inflate_blocks(Bytes data, bool header64, bool big_endian, uint64_t expected_bytes,
                                      std::size_t& consumed) {
  const std::size_t w = header64 ? 8 : 4;
  if (data.size() < 3 * w)
    throw ZlibBlockError(0, "truncated compressed-array header (" + std::to_string(data.size()) + " bytes)");
  const uint64_t nblocks = read_word(data, 0, header64, big_endian);
  const uint64_t block = read_word(data, w, header64, big_endian);
  const uint64_t last = read_word(data, 2 * w, header64, big_endian);
  uint64_t header_bytes = 0;
  if (nblocks > data.size() / w || !checked_mul(3 + nblocks, w, header_bytes) || header_bytes > data.size())
    throw ZlibBlockError(0, "compressed-array header declares " + std::to_string(nblocks) + " blocks but only " +
                                std::to_string(data.size()) + " bytes are present");
  if (last > block)
    throw ZlibBlockError(2 * w,
                         "last block size " + std::to_string(last) + " exceeds block size " + std::to_string(block));
  uint64_t total = 0;
  if (nblocks > 0) {
    uint64_t full = 0;
    const uint64_t nfull = last == 0 ? nblocks : nblocks - 1;
    if (!checked_mul(nfull, block, full) || !checked_add(full, last, total))
      throw ZlibBlockError(0, "compressed-array size overflows");
  }
  if (total != expected_bytes)
    throw ZlibBlockError(
        0, "compressed array holds " + std::to_string(total) + " bytes, expected " + std::to_string(expected_bytes));
  // Validate every block's compressed size and ratio before allocating the output.
  uint64_t pos = header_bytes;
  for (uint64_t b = 0; b < nblocks; ++b) {
    const std::size_t at = static_cast<std::size_t>(3 + b) * w;
    const uint64_t csize = read_word(data, at, header64, big_endian);
    const uint64_t usize = (b + 1 == nblocks && last != 0) ? last : block;
    if (csize > data.size() - pos)
      throw ZlibBlockError(at, "block " + std::to_string(b) + " declares " + std::to_string(csize) +
                                   " compressed bytes, " + std::to_string(data.size() - pos) + " remain");
    if (usize > csize * max_inflate_ratio + inflate_slack)
      throw ZlibBlockError(at, "block " + std::to_string(b) + " claims " + std::to_string(usize) + " bytes from " +
                                   std::to_string(csize) + " compressed bytes, more than zlib can expand");
    pos += csize;
  }
  std::vector<std::byte> out(static_cast<std::size_t>(total));
  pos = header_bytes;
  uint64_t written = 0;
  for (uint64_t b = 0; b < nblocks; ++b) {
    const uint64_t csize = read_word(data, static_cast<std::size_t>(3 + b) * w, header64, big_endian);
    const uint64_t usize = (b + 1 == nblocks && last != 0) ? last : block;
    if (csize > std::numeric_limits<uLong>::max() || usize > std::numeric_limits<uLongf>::max())
      throw ZlibBlockError(pos, "block too large for zlib");
    auto got = static_cast<uLongf>(usize);
    const int rc = uncompress(reinterpret_cast<Bytef*>(out.data() + written), &got,
                              reinterpret_cast<const Bytef*>(data.data() + pos), static_cast<uLong>(csize));
    if (rc != Z_OK)
      throw ZlibBlockError(pos, "block " + std::to_string(b) + " is not a valid zlib stream of " +
                                    std::to_string(usize) + " bytes (" +
                                    (rc == Z_BUF_ERROR ? "size mismatch or truncated" : zError(rc)) + ")");
    if (got != usize)
      throw ZlibBlockError(pos, "block " + std::to_string(b) + " inflates to " + std::to_string(got) +
                                    " bytes, header says " + std::to_string(usize));
    pos += csize;
    written += usize;
  }
  consumed = static_cast<std::size_t>(pos);
  return out;
}

ZlibBlockWriter::ZlibBlockWriter(int level, std::size_t block_size) : level_(level), block_size_(block_size) {
  pending_.reserve(block_size_);
}

void ZlibBlockWriter::write(const void* data, std::size_t n) {
  const auto* p = static_cast<const std::byte*>(data);
  total_ += n;
  while (n > 0) {
    if (pending_.empty() && n >= block_size_) {
      compress_block(p, block_size_);
      p += block_size_;
      n -= block_size_;
      continue;
    }
    const std::size_t take = std::min(n, block_size_ - pending_.size());
    pending_.insert(pending_.end(), p, p + take);
    p += take;
    n -= take;
    if (pending_.size() == block_size_) {
      compress_block(pending_.data(), pending_.size());
      pending_.clear();
    }
  }
}

void ZlibBlockWriter::finish() {
  if (!pending_.empty()) compress_block(pending_.data(), pending_.size());
  pending_.clear();
}

void ZlibBlockWriter::compress_block(const std::byte* p, std::size_t n) {
  const std::size_t at = compressed_.size();
  uLongf bound = compressBound(static_cast<uLong>(n));
  compressed_.resize(at + bound);
  const int rc = compress2(reinterpret_cast<Bytef*>(compressed_.data() + at), &bound, reinterpret_cast<const Bytef*>(p),
                           static_cast<uLong>(n), level_);
  if (rc != Z_OK) throw std::runtime_error(std::string("zlib compress2 failed: ") + zError(rc));
  compressed_.resize(at + bound);
  block_sizes_.push_back(bound);
}

std::vector<std::byte> ZlibBlockWriter::header(bool header64) const {
  std::vector<uint64_t> words;
  words.reserve(3 + block_sizes_.size());
  words.push_back(block_sizes_.size());
  words.push_back(block_size_);
  words.push_back(total_ % block_size_);
  words.insert(words.end(), block_sizes_.begin(), block_sizes_.end());
  std::vector<std::byte> out(words.size() * (header64 ? 8 : 4));
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (header64) {
      std::memcpy(out.data() + 8 * i, &words[i], 8);
    } else {
      if (words[i] > std::numeric_limits<uint32_t>::max())
        throw std::invalid_argument("compressed-array header value " + std::to_string(words[i]) +
                                    " needs UInt64 headers");
      const auto w = static_cast<uint32_t>(words[i]);
      std::memcpy(out.data() + 4 * i, &w, 4);
    }
  }
  return out;
}

}  // namespace msk::io::meshio
