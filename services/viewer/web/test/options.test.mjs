// Unit tests (node --test) of the page's options and of the message rate it asks the bridge
// for (rate.js). No browser needed.

import test from 'node:test';
import assert from 'node:assert/strict';
import { pageOptions, settle } from '../src/options.js';
import { AdaptiveRate, rateForDraws, RATE_MIN, RATE_MAX } from '../src/rate.js';
import { BONE_TRIANGLES, MUSCLE_TRIANGLES } from '../src/simplify.js';

test('rate: about what the page draws, within 5 … 60', () => {
  assert.equal(rateForDraws(0), RATE_MIN);
  assert.equal(rateForDraws(10), 15);
  assert.equal(rateForDraws(20), 27);
  assert.equal(rateForDraws(100), RATE_MAX);
});

test('rate: lowered only when messages went undrawn, raised when the page draws more', () => {
  const r = new AdaptiveRate();
  assert.equal(r.rate, 60);
  assert.equal(r.update(10, 10), null, 'a 10 Hz source, every message drawn: no throttling');
  assert.equal(r.update(0, 0), null, 'paused: nothing came');
  assert.equal(r.update(10, 57), 15, 'drew 10 of 57');
  assert.equal(r.update(11, 15), null, 'within the dead band');
  assert.equal(r.update(15, 15), 21, 'drew all it was sent');
  assert.equal(r.update(30, 21), 40);
  assert.equal(r.update(60, 40), 60);
  assert.equal(r.changes, 4);
});

test('rate: updated once a second from the second past', () => {
  const r = new AdaptiveRate();
  assert.equal(r.tick(0, 0, 0), null, 'the first call starts the window');
  assert.equal(r.tick(500, 10, 30), null);
  assert.equal(r.tick(1000, 10, 57), 15, '10 drawn of 57 received');
  assert.equal(r.tick(1500, 10, 65), null);
  assert.equal(r.tick(2001, 11, 72), null, '11 of 15: within the dead band');
  assert.equal(r.tick(9000, 1, 200), null, 'after a gap (a hidden tab): no update');
  assert.equal(r.rate, 15);
});

test('rate: a fixed rate is never changed', () => {
  for (const fixed of [0, 30]) {
    const r = new AdaptiveRate(fixed);
    assert.equal(r.rate, fixed);
    assert.equal(r.update(5, 60), null);
    assert.equal(r.rate, fixed);
  }
});

test('options: defaults, on hardware and on software WebGL', () => {
  const o = pageOptions('');
  assert.equal(o.rate, null);
  assert.equal(o.renderAlways, false);
  assert.equal(o.follow, true);
  assert.equal(o.antialias, null);
  assert.deepEqual(settle(o, false), { boneTriangles: 0, muscleTriangles: 0, scale: 1 });
  assert.deepEqual(settle(o, true), { boneTriangles: BONE_TRIANGLES, muscleTriangles: MUSCLE_TRIANGLES, scale: 1 });
});

test('options: given ones win on either GL', () => {
  const o = pageOptions('?rate=0&render=always&follow=0&antialias=1&bones=full&muscles=4000&scale=0.5');
  assert.equal(o.rate, 0);
  assert.equal(o.renderAlways, true);
  assert.equal(o.follow, false);
  assert.equal(o.antialias, true);
  for (const software of [false, true]) {
    assert.deepEqual(settle(o, software), { boneTriangles: 0, muscleTriangles: 4000, scale: 0.5 });
  }
  assert.equal(pageOptions('?scale=0.1').scale, 0.25);
  assert.equal(pageOptions('?scale=3').scale, 1);
  assert.equal(pageOptions('?scale=x').scale, null);
  assert.equal(pageOptions('?rate=fast').rate, null);
  assert.equal(settle(pageOptions('?bones=0'), true).boneTriangles, BONE_TRIANGLES, 'bones=0 is no count: the default');
});
