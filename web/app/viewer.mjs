// What every view draws through: the renderer, lights, ground grid, orbit camera, resize, the
// render loop, and the character being shown (the page's content, which every view reads).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const BACKGROUND = 0x25282e;
const FOV = 40;
// Camera directions for framing, best first: in front of a character facing +Z, a little to its
// left and above; then turned about the figure and raised, for when the ground is in the way.
const VIEW_DIRECTION = new THREE.Vector3(0.55, 0.3, 1).normalize();
const FRAMING_DIRECTIONS = [0, 25, 45, 65].flatMap((raise) => [0, 50, -70, 100, -120, 180].map((turn) => {
  if (!raise && !turn) return VIEW_DIRECTION;
  const elevation = Math.asin(VIEW_DIRECTION.y) + THREE.MathUtils.degToRad(raise);
  const azimuth = Math.atan2(VIEW_DIRECTION.x, VIEW_DIRECTION.z) + THREE.MathUtils.degToRad(turn);
  const flat = Math.cos(Math.min(elevation, THREE.MathUtils.degToRad(80)));
  return new THREE.Vector3(flat * Math.sin(azimuth), Math.sin(Math.min(elevation, THREE.MathUtils.degToRad(80))), flat * Math.cos(azimuth));
}));

/**
 * A size × size metre grid on y = 0 with 1 m cells, the axes through the origin brighter. Each line
 * is split into 1 m segments: some rasterisers (SwiftShader, used headless) drop a whole line that
 * crosses the near plane, and a long grid line under the camera always does.
 */
function groundGrid(size, color, axisColor) {
  const half = size / 2;
  const positions = [], colors = [];
  const c = new THREE.Color(color), axis = new THREE.Color(axisColor);
  for (let i = -half; i <= half; ++i) {
    const col = i === 0 ? axis : c;
    for (let t = -half; t < half; ++t) {
      positions.push(t, 0, i, t + 1, 0, i, i, 0, t, i, 0, t + 1);
      for (let k = 0; k < 4; ++k) colors.push(col.r, col.g, col.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
  const grid = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true }));
  grid.name = 'ground grid';
  return grid;
}

export class Viewer {
  /** container: the element the canvas fills. Throws if WebGL is unavailable (caller reports it). */
  constructor(container) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
    this.renderer.setSize(container.clientWidth, container.clientHeight);
    container.append(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(BACKGROUND);
    this.scene.add(new THREE.HemisphereLight(0xdde6ff, 0x3a3128, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);
    this.grid = groundGrid(40, 0x4c525e, 0x8a93a6);
    this.scene.add(this.grid);

    this.camera = new THREE.PerspectiveCamera(FOV, 1, 0.01, 1000);
    this.camera.position.set(2, 1.5, 4);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 1, 0);
    this.controls.update();

    this.character = null;
    this.split = null; // see render()
    this.#resize(container);
    new ResizeObserver(() => this.#resize(container)).observe(container);
  }

  #resize(container) {
    const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.needsRender = true;
  }

  /** Replaces the shown character (a Character of ./character.mjs, or null); disposes the old one. */
  setCharacter(character) {
    if (this.character) {
      this.scene.remove(this.character.group);
      this.character.dispose();
    }
    this.character = character;
    if (character) {
      this.scene.add(character.group);
      // 1 m cells for a human; a figure in other units (cm, 79-unit fox) gets cells of its scale.
      const cell = 10 ** Math.floor(Math.log10(character.height() / 1.8) + 0.5);
      this.grid.scale.setScalar(Number.isFinite(cell) ? cell : 1);
    }
    this.needsRender = true;
  }

  /**
   * The camera ({ position, target }) that fits `character`'s current bounds in the view, or null:
   * from the first of FRAMING_DIRECTIONS for which clear(camera, box) holds (else the first).
   */
  characterFraming({ character = this.character, clear = () => true } = {}) {
    const box = character?.bounds();
    if (!box || box.isEmpty()) return null;
    const size = box.getSize(new THREE.Vector3());
    const center = box.getCenter(new THREE.Vector3());
    const radius = Math.max(size.length() / 2, 1e-3);
    const distance = radius / Math.sin(THREE.MathUtils.degToRad(FOV / 2)) * 1.05;
    const from = (d) => ({ target: center.toArray(), position: center.clone().addScaledVector(d, distance).toArray() });
    for (const d of FRAMING_DIRECTIONS) {
      const f = from(d);
      if (clear(f, box)) return f;
    }
    return from(FRAMING_DIRECTIONS[0]);
  }

  /** { position: [x,y,z], target: [x,y,z] } in world units. */
  getCamera() {
    return { position: this.camera.position.toArray(), target: this.controls.target.toArray() };
  }

  setCamera({ position, target }) {
    this.camera.position.fromArray(position);
    this.controls.target.fromArray(target);
    const distance = this.camera.position.distanceTo(this.controls.target);
    this.camera.near = Math.max(1e-4, distance / 200);
    this.camera.far = Math.max(100, distance * 200);
    this.camera.updateProjectionMatrix();
    this.camera.lookAt(this.controls.target);
    this.needsRender = true;
  }

  /** Moves camera and target together (following the root). */
  translateCamera(delta) {
    this.camera.position.add(delta);
    this.controls.target.add(delta);
    this.needsRender = true;
  }

  /**
   * Runs the loop: each animation frame calls update(dt) (seconds since the last, at most 0.1),
   * turns the orbit damping, and draws when something changed. Until settle() returns true (the
   * page's first result is on screen) it draws every frame and asks again after each.
   */
  run(update, settle) {
    let previous = performance.now();
    let settled = false;
    const tick = (now) => {
      // rAF times can precede the performance.now() taken before the first frame; a hidden tab
      // must not jump far ahead.
      const dt = Math.min(0.1, Math.max(0, (now - previous) / 1000));
      previous = now;
      update(dt);
      if (this.controls.enableDamping) this.controls.update();
      if (this.needsRender || !settled) {
        this.render();
        settled ||= settle();
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  /**
   * Draws the scene; with `split` set ([left(), right()]: each sets what its half shows) it draws
   * the two halves side by side through the one camera.
   */
  render() {
    if (!this.split) this.renderer.render(this.scene, this.camera);
    else {
      const { x: w, y: h } = this.renderer.getSize(new THREE.Vector2());
      const half = Math.floor(w / 2);
      this.camera.aspect = half / h;
      this.camera.updateProjectionMatrix();
      this.renderer.setScissorTest(true);
      this.split.forEach((showHalf, i) => {
        showHalf();
        this.renderer.setViewport(i * half, 0, half, h);
        this.renderer.setScissor(i * half, 0, half, h);
        this.renderer.render(this.scene, this.camera);
      });
      this.renderer.setScissorTest(false);
      this.renderer.setViewport(0, 0, w, h);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
    }
    this.needsRender = false;
  }
}
