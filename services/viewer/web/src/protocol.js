// Decodes one binary message of the msk-viewer wire protocol (services/viewer/PROTOCOL.md):
// "MSKV", version, header length, JSON header, then the array area. No DOM or three.js here,
// so the Node tests can import it too.

export const MAGIC = 'MSKV';
export const VERSION = 1;

const ELEMENT = { f32: Float32Array, u32: Uint32Array, u8: Uint8Array };
const decoder = new TextDecoder('utf-8', { fatal: true });

export class ProtocolError extends Error {}

// Returns {header, arrays, bytes}: `arrays(ref)` turns an {offset, count, type} reference
// from the header into a typed-array view of the message (no copy), checking it lies in the
// array area, so a malformed message fails here and not somewhere in the scene code.
export function parseMessage(buffer) {
  if (!(buffer instanceof ArrayBuffer)) throw new ProtocolError('not a binary message');
  if (buffer.byteLength < 12) throw new ProtocolError(`message of ${buffer.byteLength} bytes is shorter than its prefix`);
  const prefix = new DataView(buffer, 0, 12);
  const magic = String.fromCharCode(prefix.getUint8(0), prefix.getUint8(1), prefix.getUint8(2), prefix.getUint8(3));
  if (magic !== MAGIC) throw new ProtocolError(`bad magic ${JSON.stringify(magic)}`);
  const version = prefix.getUint32(4, true);
  if (version !== VERSION) throw new ProtocolError(`protocol version ${version}, this page speaks ${VERSION}`);
  const headerBytes = prefix.getUint32(8, true);
  if (headerBytes % 4 !== 0) throw new ProtocolError(`header length ${headerBytes} is not a multiple of 4`);
  if (12 + headerBytes > buffer.byteLength) throw new ProtocolError(`header length ${headerBytes} runs past the message (${buffer.byteLength} bytes)`);
  let header;
  try {
    header = JSON.parse(decoder.decode(new Uint8Array(buffer, 12, headerBytes)));
  } catch (e) {
    throw new ProtocolError(`header is not UTF-8 JSON: ${e.message}`);
  }
  if (header === null || typeof header !== 'object' || typeof header.type !== 'string') {
    throw new ProtocolError('header is not an object with a "type"');
  }
  const areaStart = 12 + headerBytes;
  const arrays = (ref, expectedType) => {
    if (!ref || typeof ref !== 'object') throw new ProtocolError('missing array reference');
    const { offset, count, type } = ref;
    const Ctor = ELEMENT[type];
    if (!Ctor) throw new ProtocolError(`unknown array type ${JSON.stringify(type)}`);
    if (expectedType && type !== expectedType) throw new ProtocolError(`array of ${type}, expected ${expectedType}`);
    if (!Number.isInteger(offset) || !Number.isInteger(count) || offset < 0 || count < 0) {
      throw new ProtocolError(`bad array reference ${JSON.stringify(ref)}`);
    }
    if (offset % 4 !== 0) throw new ProtocolError(`array offset ${offset} is not 4-byte aligned`);
    const end = offset + count * Ctor.BYTES_PER_ELEMENT;
    // An empty array may point anywhere; a non-empty one must sit in the array area.
    if (count > 0 && (offset < areaStart || end > buffer.byteLength)) {
      throw new ProtocolError(`array [${offset}, ${end}) lies outside the array area [${areaStart}, ${buffer.byteLength})`);
    }
    return count > 0 ? new Ctor(buffer, offset, count) : new Ctor(0);
  };
  return { header, arrays, bytes: buffer.byteLength };
}

// Receive time on the same clock as the bus stamps (ms since the Unix epoch, with a fraction).
export function nowEpochMs() {
  return performance.timeOrigin + performance.now();
}
