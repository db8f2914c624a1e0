// The page's options, from the query string (see README.md). Some defaults depend on
// whether WebGL runs on the CPU (SwiftShader, llvmpipe), where every triangle and pixel
// costs: those are settled by settle() once the renderer knows. No DOM here, so the Node
// tests can import it too.
//
//   rate=N          frame messages a second asked of the bridge, fixed (0: as fast as the page
//                   reads them); default: about what the page draws, 5 … 60 (rate.js)
//   render=always   draw every animation frame (default: only when something changed)
//   follow=0        the camera stays put instead of following the subject through the lab
//   antialias=0|1   default: on, except on software WebGL
//   bones=full|N    rigid meshes drawn with every triangle sent, or simplified to about N
//                   in all (shared by area)
//   muscles=full|N  muscle surfaces likewise; both default to full, except on software
//                   WebGL, where BONE_TRIANGLES and MUSCLE_TRIANGLES (simplify.js)
//   scale=S         the canvas drawn at S × the display's pixels (0.25 … 1), stretched to the
//                   view: fewer pixels to fill and composite, a softer picture; default 1 (on
//                   software WebGL 0.75 gains ~15 % at 1280×720, nothing at 960×540)

import { BONE_TRIANGLES, MUSCLE_TRIANGLES } from './simplify.js';

const NUMBER = /^[0-9]+(\.[0-9]+)?$/;
const COUNT = /^[1-9][0-9]*$/;

function budget(value, softwareDefault) {
  if (value === 'full') return { value: 0, given: true };
  if (COUNT.test(value || '')) return { value: Number(value), given: true };
  return { value: softwareDefault, given: false };
}

export function pageOptions(search) {
  const q = new URLSearchParams(search);
  const scale = NUMBER.test(q.get('scale') || '') ? Math.min(1, Math.max(0.25, Number(q.get('scale')))) : null;
  return {
    rate: NUMBER.test(q.get('rate') || '') ? Number(q.get('rate')) : null, // null: adaptive
    renderAlways: q.get('render') === 'always',
    follow: q.get('follow') !== '0',
    antialias: q.has('antialias') ? q.get('antialias') !== '0' : null, // null: by the GL
    bones: budget(q.get('bones'), BONE_TRIANGLES),
    muscles: budget(q.get('muscles'), MUSCLE_TRIANGLES),
    scale,
  };
}

// The options that depend on software WebGL, settled: {boneTriangles, muscleTriangles, scale}.
export function settle(options, software) {
  const pick = (b) => (b.given || software ? b.value : 0);
  return {
    boneTriangles: pick(options.bones),
    muscleTriangles: pick(options.muscles),
    scale: options.scale ?? 1,
  };
}
