#include "codec.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <limits>

namespace mcap::detail {
namespace {

struct Lz4Dctx {
  LZ4F_dctx* ctx = nullptr;
  Lz4Dctx() {
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::bad_alloc();
  }
  ~Lz4Dctx() { LZ4F_freeDecompressionContext(ctx); }
  Lz4Dctx(const Lz4Dctx&) = delete;
  Lz4Dctx& operator=(const Lz4Dctx&) = delete;
};

struct ZstdDctxFree {
  void operator()(ZSTD_DCtx* c) const noexcept { ZSTD_freeDCtx(c); }
};

// a * b + c, saturating.
uint64_t sat(uint64_t a, uint64_t b, uint64_t c) noexcept {
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  if (b != 0 && a > (kMax - c) / b) return kMax;
  return a * b + c;
}

void decompress_lz4(ByteSpan data, Buffer& out) {
  Lz4Dctx dctx;
  const auto* src = reinterpret_cast<const char*>(data.data());
  auto* dst = reinterpret_cast<char*>(out.data.get());
  size_t in = 0;
  size_t produced = 0;
  {
    LZ4F_frameInfo_t info{};
    size_t consumed = data.size();
    const size_t r = LZ4F_getFrameInfo(dctx.ctx, &info, src, &consumed);
    if (LZ4F_isError(r)) throw Malformed(std::string("lz4: ") + LZ4F_getErrorName(r));
    if (info.contentSize != 0 && info.contentSize != out.size) {
      throw Malformed("lz4 frame holds " + std::to_string(info.contentSize) + " bytes, the chunk claims " +
                      std::to_string(out.size));
    }
    in = consumed;
  }
  for (;;) {
    size_t src_size = data.size() - in;
    size_t dst_size = out.size - produced;
    const size_t r = LZ4F_decompress(dctx.ctx, dst + produced, &dst_size, src + in, &src_size, nullptr);
    if (LZ4F_isError(r)) throw Malformed(std::string("lz4: ") + LZ4F_getErrorName(r));
    in += src_size;
    produced += dst_size;
    if (r == 0 && in == data.size()) break;  // the (last) frame is complete
    if (src_size == 0 && dst_size == 0) {
      if (in == data.size()) throw Malformed("lz4 frame is truncated");
      throw Malformed("lz4 data decompresses to more than the chunk's " + std::to_string(out.size) + " bytes");
    }
  }
  if (produced != out.size) {
    throw Malformed("lz4 data decompresses to " + std::to_string(produced) + " bytes, the chunk claims " +
                    std::to_string(out.size));
  }
}

void decompress_zstd(ByteSpan data, Buffer& out) {
  // The first frame's header states its size (a chunk is normally one frame).
  const unsigned long long content = ZSTD_getFrameContentSize(data.data(), data.size());
  if (content == ZSTD_CONTENTSIZE_ERROR) throw Malformed("zstd: not a valid zstd frame");
  if (content != ZSTD_CONTENTSIZE_UNKNOWN && content > out.size) {
    throw Malformed("zstd frame holds " + std::to_string(content) + " bytes, the chunk claims " +
                    std::to_string(out.size));
  }
  thread_local std::unique_ptr<ZSTD_DCtx, ZstdDctxFree> dctx(ZSTD_createDCtx());
  if (!dctx) throw std::bad_alloc();
  const size_t r = ZSTD_decompressDCtx(dctx.get(), out.data.get(), out.size, data.data(), data.size());
  if (ZSTD_isError(r)) throw Malformed(std::string("zstd: ") + ZSTD_getErrorName(r));
  if (r != out.size) {
    throw Malformed("zstd data decompresses to " + std::to_string(r) + " bytes, the chunk claims " +
                    std::to_string(out.size));
  }
}

}  // namespace

uint32_t crc32_combine(uint32_t crc_a, uint32_t crc_b, uint64_t length_b) noexcept {
  return static_cast<uint32_t>(::crc32_combine(crc_a, crc_b, static_cast<z_off_t>(length_b)));  // a chunk is < 2 GiB
}

uint32_t crc32_update(uint32_t crc, ByteSpan data) noexcept {
  uLong c = crc;
  const auto* p = reinterpret_cast<const Bytef*>(data.data());
  size_t left = data.size();
  while (left > 0) {
    const auto n = static_cast<uInt>(std::min<size_t>(left, 1u << 30));
    c = ::crc32(c, p, n);
    p += n;
    left -= n;
  }
  return static_cast<uint32_t>(c);
}

Compression compression_named(const std::string& name) {
  if (name.empty()) return Compression::none;
  if (name == "lz4") return Compression::lz4;
  if (name == "zstd") return Compression::zstd;
  throw Malformed("unknown compression \"" + name + "\"");
}

struct Compressor::Contexts {
  ZSTD_CCtx* zstd = nullptr;
  LZ4F_cctx* lz4 = nullptr;
  ~Contexts() {
    ZSTD_freeCCtx(zstd);
    LZ4F_freeCompressionContext(lz4);
  }
};

Compressor::Compressor(Compression c, int level) : c_(c), level_(level), ctx_(std::make_unique<Contexts>()) {
  if (c_ == Compression::zstd) {
    ctx_->zstd = ZSTD_createCCtx();
    if (ctx_->zstd == nullptr) throw std::bad_alloc();
    ZSTD_CCtx_setParameter(ctx_->zstd, ZSTD_c_compressionLevel, level_);
  } else if (c_ == Compression::lz4) {
    if (LZ4F_isError(LZ4F_createCompressionContext(&ctx_->lz4, LZ4F_VERSION))) throw std::bad_alloc();
  }
}

Compressor::~Compressor() = default;

ByteSpan Compressor::compress(ByteSpan data) {
  const auto reserve = [&](size_t bound) {
    if (out_.size < bound) out_ = Buffer::uninitialised(bound);
  };
  size_t r = 0;
  if (c_ == Compression::none) {
    return data;
  } else if (c_ == Compression::lz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = data.size();
    prefs.compressionLevel = level_;
    prefs.autoFlush = 1;  // as LZ4F_compressFrame: nothing stays buffered between the calls
    reserve(LZ4F_HEADER_SIZE_MAX + LZ4F_compressBound(data.size(), &prefs));
    // One frame, as LZ4F_compressFrame makes it, but on the kept context.
    auto* dst = reinterpret_cast<char*>(out_.data.get());
    const auto step = [&](size_t n) {
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      r += n;
    };
    step(LZ4F_compressBegin(ctx_->lz4, dst, out_.size, &prefs));
    step(LZ4F_compressUpdate(ctx_->lz4, dst + r, out_.size - r, data.data(), data.size(), nullptr));
    step(LZ4F_compressEnd(ctx_->lz4, dst + r, out_.size - r, nullptr));
  } else {
    reserve(ZSTD_compressBound(data.size()));
    r = ZSTD_compress2(ctx_->zstd, out_.data.get(), out_.size, data.data(), data.size());
    if (ZSTD_isError(r)) throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(r));
  }
  return {out_.data.get(), r};
}

uint64_t max_uncompressed_size(Compression c, uint64_t compressed_size) noexcept {
  uint64_t bound = compressed_size;
  // LZ4 expands at most ~255 times (a match costs a byte per 255 bytes); zstd's RLE and
  // repeat-match blocks reach ~32768 times.
  if (c == Compression::lz4) bound = sat(compressed_size, 256, 1 << 16);
  if (c == Compression::zstd) bound = sat(compressed_size, 65536, 1 << 16);
  return std::min(bound, kMaxRecordBytes);
}

Buffer decompress(Compression c, ByteSpan data, uint64_t uncompressed_size) {
  if (uncompressed_size > max_uncompressed_size(c, data.size())) {
    throw Malformed("chunk claims " + std::to_string(uncompressed_size) + " uncompressed bytes for " +
                    std::to_string(data.size()) + " compressed (more than " +
                    (c == Compression::none ? "uncompressed" : compression_name(c)) +
                    " data can expand to, or over the 1 GiB limit)");
  }
  Buffer out = Buffer::uninitialised(uncompressed_size);
  if (c == Compression::none) {
    if (data.size() != uncompressed_size) throw Malformed("uncompressed chunk with records of a different size");
    std::copy(data.begin(), data.end(), out.data.get());
  } else if (data.empty()) {
    if (uncompressed_size != 0) throw Malformed("empty compressed records for a non-empty chunk");
  } else if (c == Compression::lz4) {
    decompress_lz4(data, out);
  } else {
    decompress_zstd(data, out);
  }
  return out;
}

}  // namespace mcap::detail
