// The side panel: connection status, the readout, the controls and the legends. It only
// talks to the DOM; main.js decides what the controls do.

import { LAYERS } from './model.js';
import { divergingCssGradient, FIBRE_CHANGE_RANGE, VOLUME_ERROR_RANGE } from './colours.js';

const $ = (id) => document.getElementById(id);

function clockTime(ms) {
  const d = new Date(ms);
  const pad = (n, w = 2) => String(n).padStart(w, '0');
  return `${pad(d.getHours())}:${pad(d.getMinutes())}:${pad(d.getSeconds())}.${pad(d.getMilliseconds(), 3)}`;
}

export class Ui {
  // handlers: {onPause(paused), onSelect(muscle), onColourMode(mode), onFollow(on),
  //            onLayer(layer, visible)}
  constructor(handlers) {
    this.handlers = handlers;
    this.paused = false;
    this.text = {}; // last text per element: a DOM write only when it changes
    $('pause').addEventListener('click', () => {
      this.paused = !this.paused;
      $('pause').textContent = this.paused ? 'Resume' : 'Pause';
      $('pause').classList.toggle('active', this.paused);
      handlers.onPause(this.paused);
    });
    $('muscle').addEventListener('change', (e) => handlers.onSelect(e.target.value));
    $('colour-mode').addEventListener('change', (e) => {
      $('volume-legend').hidden = e.target.value !== 'volume';
      handlers.onColourMode(e.target.value);
    });
    $('follow').addEventListener('change', (e) => handlers.onFollow(e.target.checked));
    const layers = $('layers');
    for (const layer of LAYERS) {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.id = `layer-${layer}`;
      box.addEventListener('change', () => handlers.onLayer(layer, box.checked));
      label.append(box, ` ${layer}`);
      layers.append(label);
    }
    const gradient = divergingCssGradient();
    $('fibre-gradient').style.background = gradient;
    $('volume-gradient').style.background = gradient;
    $('fibre-range').textContent = `±${FIBRE_CHANGE_RANGE * 100} %`;
    $('volume-range').textContent = `±${VOLUME_ERROR_RANGE} %`;
  }

  set(id, text) {
    if (this.text[id] === text) return;
    this.text[id] = text;
    $(id).textContent = text;
  }

  setStatus(state, detail) {
    const el = $('status');
    el.className = state;
    this.set('status', detail ? `${state} — ${detail}` : state);
  }

  // Fills the muscle list and legend; keeps the selection if the new model has that muscle.
  setModel(model, colours, previous) {
    const select = $('muscle');
    select.replaceChildren();
    const names = (model.muscles || []).map((m) => m.name);
    for (const name of names) select.append(new Option(name, name));
    if (!names.length) select.append(new Option('(no muscles)', ''));
    select.value = names.includes(previous) ? previous : names[0] || '';
    const legend = $('muscle-legend');
    legend.replaceChildren();
    for (const name of names) {
      const row = document.createElement('div');
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = colours[name];
      row.append(swatch, name);
      legend.append(row);
    }
    const markers = Array.isArray(model.markers) ? model.markers.length : 0;
    this.set('model-info', `${model.subject || '?'} · revision ${model.revision} · ${model.source || '?'} · ` +
      `${(model.meshes || []).length} meshes, ${names.length} muscles, ${markers} markers`);
    return select.value;
  }

  // r: {frame, stampMs, firstStampMs, fps, latencyMs, skipped, volumeError, penetrating}
  setReadout(r) {
    this.set('frame', r.frame == null ? '–' : String(r.frame));
    this.set('time', r.stampMs == null ? '–'
      : `${clockTime(r.stampMs)} (+${((r.stampMs - r.firstStampMs) / 1000).toFixed(3)} s)`);
    this.set('fps', r.fps.toFixed(1));
    this.set('latency', r.latencyMs == null ? '–' : r.latencyMs.toFixed(1));
    this.set('skipped', String(r.skipped));
    this.set('volume-error', Number.isFinite(r.volumeError) ? `${r.volumeError.toFixed(2)} %` : '–');
    this.set('penetrating', Number.isFinite(r.penetrating) ? String(r.penetrating) : '–');
  }

  setFollowing(on) {
    $('follow').checked = on;
  }

  setProblem(text) {
    this.set('problem', text || '');
  }
}
