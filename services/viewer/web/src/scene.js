// The 3D viewport: renderer, lights, camera and orbit controls, and framing a model when it
// arrives. The model's own objects live in model.js; this file knows nothing of the protocol.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// True when WebGL runs on the CPU (SwiftShader, llvmpipe): there multisampling costs about
// as much as the rest of the frame, so it is left off.
function softwareGl() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch {
    return false;
  }
}

export class Viewport {
  // options: {antialias: true | false | null (null: on unless WebGL is software)}
  constructor(container, { antialias = null } = {}) {
    this.container = container;
    this.software = softwareGl();
    this.antialias = antialias === null ? !this.software : antialias;
    // The context is made here, opaque (alpha: false; three.js asks for alpha when it makes
    // it): the compositor then neither blends the canvas over the page nor draws what lies
    // under it, which on software WebGL is a few per cent of the frame rate.
    const canvas = document.createElement('canvas');
    const context = canvas.getContext('webgl2', { alpha: false, depth: true, stencil: false,
      antialias: this.antialias, powerPreference: 'high-performance' });
    this.renderer = new THREE.WebGLRenderer({ canvas, context: context || null, antialias: this.antialias,
      powerPreference: 'high-performance' });
    this.scale = 1;
    this.renderer.setPixelRatio(this.pixelRatio());
    this.renderer.setClearColor('#1b1e24');
    container.appendChild(this.renderer.domElement);
    this.renderer.domElement.id = 'view';

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
    this.scene.add(new THREE.HemisphereLight('#ffffff', '#404048', 1.6));
    this.headlight = new THREE.DirectionalLight('#ffffff', 1.6);
    // A light that follows the camera keeps every side of the model lit as it is orbited.
    this.camera.add(this.headlight);
    this.headlight.position.set(0.3, 0.6, 1);
    this.scene.add(this.camera);
    this.grid = null;
    this.content = null;
    // Following the subject (see follow()): the point the view is centred on, the centre it
    // was framed on, the up axis, and where the grid sat then.
    this.following = true;
    this.followRef = null;
    this.framedCentre = new THREE.Vector3();
    this.upAxis = 'y';
    this.verticalBand = 0;
    this.gridBase = new THREE.Vector3();
    this.followDelta = new THREE.Vector3();
    this.makeControls(new THREE.Vector3(0, 1, 0));
    this.camera.position.set(2, 1, 2);
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
  }

  // OrbitControls read camera.up when they are made, so a change of up axis means new controls.
  makeControls(up) {
    const target = this.controls ? this.controls.target.clone() : new THREE.Vector3();
    if (this.controls) this.controls.dispose();
    this.camera.up.copy(up);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(target);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.15;
    this.controls.addEventListener('change', () => { this.needsRender = true; });
    this.needsRender = true;
  }

  // The canvas is drawn at `scale` × the display's pixels and stretched to the view (CSS):
  // fewer pixels to fill and to composite, a softer picture.
  pixelRatio() {
    return Math.min(window.devicePixelRatio || 1, 2) * this.scale;
  }

  setScale(scale) {
    this.scale = scale;
    this.renderer.setPixelRatio(this.pixelRatio());
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.needsRender = true;
  }

  setContent(object) {
    if (this.content) this.scene.remove(this.content);
    this.content = object;
    if (object) this.scene.add(object);
    this.needsRender = true;
  }

  // A standing body is taller than it is deep or wide, so the longest of the Y and Z extents
  // is taken as up: this is how both Y-up (OpenSim) and Z-up (lab) models come out upright.
  frame(box) {
    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    const zUp = size.z > size.y;
    const up = zUp ? new THREE.Vector3(0, 0, 1) : new THREE.Vector3(0, 1, 0);
    this.makeControls(up);
    // Looking from in front and a little to the side and above, as a person would stand.
    const dir = zUp ? new THREE.Vector3(1, -0.8, 0.35) : new THREE.Vector3(1, 0.35, 0.8);
    dir.normalize();
    const radius = Math.max(size.length() / 2, 1e-3);
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const fit = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * this.camera.aspect));
    const distance = (radius / Math.sin(fit / 2)) * 1.05;
    this.camera.near = distance / 100;
    this.camera.far = distance * 20;
    this.camera.position.copy(centre).addScaledVector(dir, distance);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.placeGrid(box, up, radius);
    this.framedCentre.copy(centre);
    this.followRef = centre.clone();
    this.upAxis = zUp ? 'z' : 'y';
    this.verticalBand = 0.2 * size[this.upAxis];
    this.gridBase.copy(this.grid.position);
  }

  setFollowing(on) {
    this.following = on;
    this.needsRender = true;
  }

  // Keeps the subject in view as it moves through the lab: the camera and its orbit target
  // are carried along by the subject's displacement since the last call (point: where the
  // centre of the framed box is now, ModelScene.anchor), so the user's orbit, zoom and pan
  // are kept. Along the floor the view follows exactly; up and down only beyond a band of a
  // fifth of the body's height, so the floor does not bob with the pelvis but a subject far
  // above or below its rest place is still found. The grid moves in whole metres, so its
  // lines stay where they are in the lab and the walk shows against them. Off: the view
  // stays; on again, it catches up with the subject.
  follow(point) {
    if (!this.following || !this.followRef || !point) return;
    const d = this.followDelta.subVectors(point, this.followRef);
    const v = d[this.upAxis];
    d[this.upAxis] = Math.abs(v) > this.verticalBand ? v - Math.sign(v) * this.verticalBand : 0;
    if (!Number.isFinite(d.x + d.y + d.z) || d.lengthSq() < 1e-12) return;
    this.camera.position.add(d);
    this.controls.target.add(d);
    this.followRef.add(d);
    if (this.grid) {
      for (const axis of ['x', 'y', 'z']) {
        const offset = this.followRef[axis] - this.framedCentre[axis];
        this.grid.position[axis] = this.gridBase[axis] + (axis === this.upAxis ? offset : Math.round(offset));
      }
    }
    this.needsRender = true;
  }

  placeGrid(box, up, radius) {
    if (this.grid) { this.scene.remove(this.grid); this.grid.geometry.dispose(); this.grid.material.dispose(); }
    // A grid of 10 cm squares under the model's feet, for scale and a sense of the floor: an
    // even number of metres across, 1 m or more beyond the model on every side, as it is
    // moved in whole metres to stay under a walking subject.
    const extent = 2 * Math.max(1, Math.ceil(radius * 1.5)) + 2;
    this.grid = new THREE.GridHelper(extent, extent * 10, '#4a505c', '#2c313a');
    if (up.z === 1) {
      this.grid.rotation.x = Math.PI / 2;
      this.grid.position.set((box.min.x + box.max.x) / 2, (box.min.y + box.max.y) / 2, box.min.z);
    } else {
      this.grid.position.set((box.min.x + box.max.x) / 2, box.min.y, (box.min.z + box.max.z) / 2);
    }
    this.scene.add(this.grid);
  }

  // The GL time of one frame: the median of n frames drawn back to back, each waited for (a
  // one-pixel read), in ms. Measures the drawing alone, without compositing or frame data.
  measureDraw(n = 20) {
    const gl = this.renderer.getContext(), px = new Uint8Array(4);
    const draw = () => {
      this.renderer.render(this.scene, this.camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    };
    draw();
    const times = [];
    for (let i = 0; i < n; i++) {
      const t0 = performance.now();
      draw();
      times.push(performance.now() - t0);
    }
    return times.sort((a, b) => a - b)[n >> 1];
  }

  // Draws only when something changed (new frame data, the camera moved, a toggle), unless
  // `always`: a monitor left open should not keep a core busy redrawing the same picture.
  // Returns whether it drew.
  render(always = false) {
    this.controls.update(); // fires 'change' while the camera moves, damping included
    if (!always && !this.needsRender) return false;
    this.needsRender = false;
    this.renderer.render(this.scene, this.camera);
    return true;
  }
}
