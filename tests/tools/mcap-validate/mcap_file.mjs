// What validate.mjs and decode.mjs share: chunk decompression that checks each chunk's
// uncompressed size, and an @mcap/core IReadable over an open file handle.
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

export const decompressHandlers = {
  zstd: (buffer, size) => checkedSize("zstd", zstdDecompress(buffer), size),
  lz4: (buffer, size) => checkedSize("lz4", Uint8Array.from(lz4.decompress(buffer, Number(size))), size),
};

function checkedSize(name, out, size) {
  if (BigInt(out.length) !== size) {
    throw new Error(`${name} chunk decompressed to ${out.length} bytes, the chunk says ${size}`);
  }
  return out;
}

// An IReadable over an open file handle.
export class FileReadable {
  constructor(handle, size) {
    this.handle = handle;
    this.bytes = size;
  }
  async size() {
    return BigInt(this.bytes);
  }
  async read(offset, length) {
    const out = new Uint8Array(Number(length));
    for (let done = 0; done < out.length; ) {
      const { bytesRead } = await this.handle.read(out, done, out.length - done, Number(offset) + done);
      if (bytesRead === 0) throw new Error(`short read at byte ${Number(offset) + done}`);
      done += bytesRead;
    }
    return out;
  }
}
