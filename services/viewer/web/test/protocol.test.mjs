// Unit tests (node --test) of the page's decoder and frame-state merging against messages
// the mock scene encodes from PROTOCOL.md. No browser needed.

import test from 'node:test';
import assert from 'node:assert/strict';
import { parseMessage, ProtocolError } from '../src/protocol.js';
import { FrameState } from '../src/state.js';
import { MockScene, MessageBuilder } from './mock_scene.mjs';

const toArrayBuffer = (buf) => buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);

test('model message: prefix, header and arrays as PROTOCOL.md lays them out', () => {
  const scene = new MockScene({ muscles: 3 });
  const buf = scene.modelMessage();
  assert.equal(buf.subarray(0, 4).toString('latin1'), 'MSKV');
  assert.equal(buf.readUInt32LE(4), 1);
  const H = buf.readUInt32LE(8);
  assert.equal(H % 4, 0);
  const { header, arrays } = parseMessage(toArrayBuffer(buf));
  assert.equal(header.type, 'model');
  assert.equal(header.muscles.length, 3);
  for (const m of header.meshes) {
    assert.ok(m.vertices.offset >= 12 + H && m.vertices.offset % 4 === 0);
    const v = arrays(m.vertices, 'f32'), t = arrays(m.triangles, 'u32');
    assert.equal(v.length % 3, 0);
    assert.equal(t.length % 3, 0);
    assert.ok(Math.max(...t) < v.length / 3);
  }
});

test('frame message: every item resolves and fits the model', () => {
  const scene = new MockScene({ muscles: 2, fibres: 8, segmentsPerFibre: 5 });
  const model = parseMessage(toArrayBuffer(scene.modelMessage())).header;
  const { header, arrays } = parseMessage(toArrayBuffer(scene.frameMessage({ full: true })));
  assert.equal(header.type, 'frame');
  const state = new FrameState();
  const r = state.merge(header, arrays);
  assert.equal(r.markers.positions.length, model.markers.length * 3);
  assert.equal(r.markers.valid.length, model.markers.length);
  for (const f of r.fibres) assert.equal(f.points.length, 8 * 6 * 3);
  for (const m of r.meshes) {
    const mesh = model.meshes.find((x) => x.name === `${m.muscle}_mesh`);
    assert.equal(m.vertices.length, mesh.vertices.count);
  }
  assert.ok(state.dirty.has('poses') && state.dirty.has('fibres:vasti_r'));
});

test('a frame without markers keeps the markers of the one before', () => {
  const scene = new MockScene();
  const state = new FrameState();
  scene.frameIndex = 1; // the next frames are 2 (full) and 3 (odd: markers left out)
  const first = parseMessage(toArrayBuffer(scene.frameMessage({ full: true })));
  state.merge(first.header, first.arrays);
  const kept = state.markers;
  assert.ok(kept);
  const second = parseMessage(toArrayBuffer(scene.frameMessage({ full: false })));
  assert.equal(second.header.markers, undefined);
  state.dirty.clear();
  state.merge(second.header, second.arrays);
  assert.equal(state.markers, kept);
  assert.ok(!state.dirty.has('markers'));
  assert.ok(state.dirty.has('poses'));
});

function message(header, arrays = [], patch) {
  const b = new MessageBuilder();
  const refs = arrays.map((a) => b.add(a));
  const buf = b.encode(header(refs));
  if (patch) patch(buf);
  return toArrayBuffer(buf);
}

test('malformed messages are refused with a reason', () => {
  const bad = [
    ['bad magic', message(() => ({ type: 'frame' }), [], (b) => b.write('MSKX', 0, 'latin1'))],
    ['version', message(() => ({ type: 'frame' }), [], (b) => b.writeUInt32LE(2, 4))],
    ['multiple of 4', message(() => ({ type: 'frame' }), [], (b) => b.writeUInt32LE(b.readUInt32LE(8) - 1, 8))],
    ['runs past', message(() => ({ type: 'frame' }), [], (b) => b.writeUInt32LE(4096, 8))],
    ['shorter', new ArrayBuffer(8)],
  ];
  for (const [why, buf] of bad) {
    assert.throws(() => parseMessage(buf), (e) => e instanceof ProtocolError && e.message.includes(why), why);
  }
  const { arrays } = parseMessage(message((r) => ({ type: 'frame', a: r[0] }), [new Float32Array(4)]));
  const area = parseMessage(message((r) => ({ type: 'frame', a: r[0] }), [new Float32Array(4)])).header.a;
  assert.throws(() => arrays({ ...area, count: 5 }), /outside the array area/);
  assert.throws(() => arrays({ ...area, offset: 0 }), /outside the array area/);
  assert.throws(() => arrays({ ...area, offset: area.offset + 2 }), /aligned/);
  assert.throws(() => arrays({ ...area, type: 'f64' }), /unknown array type/);
  assert.throws(() => arrays(area, 'u32'), /expected u32/);
  assert.equal(arrays({ ...area, count: 0, offset: 0 }).length, 0);
});
