// The walk view's ground (built by adapt-job.mjs) drawn as a mesh, and painted on with the mouse.
import * as THREE from 'three';
import { MAX_STROKES, strokeOf } from './terrain-state.mjs';

// A dark surface just off the background, lit a little (walls darker), with 0.5 m grid lines and
// 5 cm height contours on slopes: the shape reads from the lines, and the figure stands out against the ground as
// against the sky. Colours are written as displayed (sRGB), like the background's.
const groundMaterial = () => new THREE.ShaderMaterial({
  side: THREE.DoubleSide,
  polygonOffset: true,
  polygonOffsetFactor: 1,
  polygonOffsetUnits: 1,
  vertexShader: `
    varying vec3 vWorld;
    void main() {
      vec4 w = modelMatrix * vec4(position, 1.0);
      vWorld = w.xyz;
      gl_Position = projectionMatrix * viewMatrix * w;
    }`,
  fragmentShader: `
    varying vec3 vWorld;
    float line(float v, float period) {
      float d = abs(fract(v / period + 0.5) - 0.5) * period;
      return 1.0 - smoothstep(0.0, 1.5 * fwidth(v), d);
    }
    void main() {
      // The face's own normal (a stair's tread and riser share vertices), facing up.
      vec3 n = normalize(cross(dFdx(vWorld), dFdy(vWorld)));
      if (n.y < 0.0) n = -n;
      vec3 base = vec3(0.17, 0.185, 0.21);
      float light = 0.75 + 0.25 * max(dot(n, normalize(vec3(0.4, 1.0, 0.6))), 0.0);
      // A face across a grid axis (a riser at z = 1) would alias with that axis's lines.
      float grid = max(line(vWorld.x, 0.5) * step(abs(n.x), 0.5), line(vWorld.z, 0.5) * step(abs(n.z), 0.5));
      // Contours show slopes; on level faces (a tread can sit on one) and walls they would only alias.
      float contour = line(vWorld.y + 0.025, 0.05) * smoothstep(0.002, 0.02, 1.0 - abs(n.y)) * smoothstep(0.2, 0.4, abs(n.y));
      vec3 c = base * light;
      c = mix(c, vec3(0.36, 0.42, 0.33), grid * 0.8);
      c = mix(c, vec3(0.55, 0.62, 0.4), contour * 0.7);
      gl_FragColor = vec4(c, 1.0);
    }`,
});

// One material for every ground of the page, never disposed: disposing a material releases its
// shader program, and compiling this one again blocked the page's thread 0.36–0.62 s per result
// (headless Chromium's SwiftShader).
let sharedMaterial = null;

/** The ground as a three.js mesh, replaced on each new ground. */
export class GroundView {
  constructor(scene) {
    this.scene = scene;
    this.mesh = null;
    this.vertexCount = 0;
  }
  set(ground) {
    this.setMesh(ground ? ground.mesh() : null);
  }
  /** m: a ground's mesh() ({ positions, indices }) or null. */
  setMesh(m) {
    this.clear();
    if (!m) return;
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
    g.setIndex(new THREE.BufferAttribute(m.indices, 1));
    this.mesh = new THREE.Mesh(g, (sharedMaterial ??= groundMaterial()));
    this.mesh.name = 'terrain';
    this.vertexCount = m.positions.length / 3;
    this.scene.add(this.mesh);
  }
  clear() {
    if (!this.mesh) return;
    this.scene.remove(this.mesh);
    this.mesh.geometry.dispose();
    this.mesh = null;
  }
}

/**
 * Mouse painting on the ground: with the brush on, a drag over the ground records dabs
 * (spaced by half the radius) and hands them to onStroke(dabs) when the button is released.
 * brush(): the state's { mode, radius, strength }.
 */
export function attachBrush(view, groundView, brush, onStroke) {
  const el = view.renderer.domElement;
  const ray = new THREE.Raycaster();
  let dabs = null;
  const hitAt = (e) => {
    if (!groundView.mesh) return null;
    const r = el.getBoundingClientRect();
    let x = (e.clientX - r.left) / r.width;
    const camera = view.camera, aspect = camera.aspect;
    // Side by side (compare) each half is drawn through the one camera at half the aspect.
    if (view.split) {
      x = (2 * x) % 1;
      camera.aspect = r.width / 2 / r.height;
      camera.updateProjectionMatrix();
    }
    ray.setFromCamera(new THREE.Vector2(x * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
    if (camera.aspect !== aspect) {
      camera.aspect = aspect;
      camera.updateProjectionMatrix();
    }
    return ray.intersectObject(groundView.mesh)[0]?.point ?? null;
  };
  const dab = (p) => {
    const b = brush();
    const last = dabs.at(-1);
    if (last && Math.hypot(p.x - last.x, p.z - last.z) < b.radius / 2) return;
    if (dabs.length >= MAX_STROKES) return;
    dabs.push(strokeOf(b, +p.x.toFixed(3), +p.z.toFixed(3)));
  };
  // Capture phase, so the orbit controls never see a drag that paints.
  el.addEventListener('pointerdown', (e) => {
    if (brush().mode === 'off' || e.button !== 0) return;
    const p = hitAt(e);
    if (!p) return;
    e.stopImmediatePropagation();
    el.setPointerCapture(e.pointerId);
    dabs = [];
    dab(p);
  }, true);
  el.addEventListener('pointermove', (e) => {
    if (!dabs) return;
    e.stopImmediatePropagation();
    const p = hitAt(e);
    if (p) dab(p);
  }, true);
  const end = (e) => {
    if (!dabs) return;
    e.stopImmediatePropagation();
    const done = dabs;
    dabs = null;
    if (done.length) onStroke(done);
  };
  el.addEventListener('pointerup', end, true);
  el.addEventListener('pointercancel', end, true);
}
