// Colours of the page: the fixed muscle palette and the two colour maps (fibre length change,
// muscle volume error). The maps are precomputed tables in linear RGB because three.js treats
// vertex colours as linear; the palette stays in sRGB hex because that is what the tests
// look for in a screenshot.

// Saturated, and far apart in hue (first four ≥ 60° apart, since the real model has four
// muscles and the e2e test tells them apart by hue within ±12°). Red and blue come late:
// they are the ends of the fibre map.
export const MUSCLE_PALETTE = [
  '#ff8800', // orange  32°
  '#00cc44', // green  140°
  '#ee00ee', // magenta 300°
  '#00c8ff', // cyan   193°
  '#ffe600', // yellow  54°
  '#8844ff', // violet 260°
  '#88ff00', // lime    88°
  '#ff0066', // rose   336°
];

export function muscleColour(index) {
  return MUSCLE_PALETTE[index % MUSCLE_PALETTE.length];
}

function srgbToLinear(c) {
  return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
}

// Diverging blue-white-red: t in [-1, 1] → sRGB triple.
function divergingSrgb(t) {
  const blue = [0.13, 0.35, 0.85];
  const white = [0.97, 0.97, 0.97];
  const red = [0.85, 0.12, 0.12];
  const a = Math.min(1, Math.abs(t));
  const end = t < 0 ? blue : red;
  return white.map((w, i) => w + (end[i] - w) * a);
}

const LUT_SIZE = 256;

function buildLut(fn) {
  const lut = new Float32Array(LUT_SIZE * 3);
  for (let i = 0; i < LUT_SIZE; i++) {
    const rgb = fn((i / (LUT_SIZE - 1)) * 2 - 1);
    for (let k = 0; k < 3; k++) lut[i * 3 + k] = srgbToLinear(rgb[k]);
  }
  return lut;
}

const DIVERGING_LUT = buildLut(divergingSrgb);

// Fibre length change (lengths/rest_lengths − 1) is shown over ±20 %.
export const FIBRE_CHANGE_RANGE = 0.2;

// Writes the linear RGB of a fibre length change into out[at..at+2].
export function fibreChangeColour(change, out, at) {
  let t = change / FIBRE_CHANGE_RANGE;
  if (!(t >= -1)) t = -1; // also catches NaN (rest length 0): shown as full shortening
  if (t > 1) t = 1;
  const i = Math.round((t + 1) * 0.5 * (LUT_SIZE - 1)) * 3;
  out[at] = DIVERGING_LUT[i];
  out[at + 1] = DIVERGING_LUT[i + 1];
  out[at + 2] = DIVERGING_LUT[i + 2];
}

// Muscle volume error (percent, signed) is shown over ±VOLUME_ERROR_RANGE % with the same
// diverging map: white is a volume-preserving deformation.
export const VOLUME_ERROR_RANGE = 5;

export function volumeErrorCss(percent) {
  const t = Number.isFinite(percent) ? percent / VOLUME_ERROR_RANGE : 0;
  const rgb = divergingSrgb(Math.max(-1, Math.min(1, t)));
  return '#' + rgb.map((c) => Math.round(c * 255).toString(16).padStart(2, '0')).join('');
}

// CSS gradient for the legends, so they match the maps.
export function divergingCssGradient() {
  const stops = [-1, -0.5, 0, 0.5, 1].map((t) => {
    const rgb = divergingSrgb(t).map((c) => Math.round(c * 255));
    return `rgb(${rgb.join(',')}) ${((t + 1) * 50).toFixed(0)}%`;
  });
  return `linear-gradient(to right, ${stops.join(', ')})`;
}
