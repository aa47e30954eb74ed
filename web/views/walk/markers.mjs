// What the feet do, drawn over the walk view: a disc on the ground where each foot point is locked
// during a contact (coloured by leg), and the ankle paths of a clip as lines. The disc stays where
// the point landed, so a foot that slides moves off its disc. Positions come from the core's pose
// (asset.modelMatrices / modelPositions), the contacts from the adapt report (the input's contacts).
import * as THREE from 'three';

const LEG_COLOURS = [0x4fc3ff, 0xff8a4f, 0x9be564, 0xe57bff]; // left, right, then any other legs
const DISC_RADIUS = 0.035; // × figure height
const DISC_LIFT = 0.004; // m above the point's height: over the ground, under the sole
const legColour = (leg) => new THREE.Color(LEG_COLOURS[leg % LEG_COLOURS.length] ?? LEG_COLOURS[0]);

/** Model-space position of foot point p (report.points[i]) of character at frame f, or null. */
function pointAt(character, clip, p, f) {
  const j = character.info.jointNames.indexOf(p.joint);
  const m = j >= 0 ? character.asset.modelMatrices(clip, f) : null;
  if (!m) return null;
  const o = p.offset ?? [0, 0, 0];
  return new THREE.Vector3(o[0], o[1], o[2]).applyMatrix4(new THREE.Matrix4().fromArray(m, j * 16));
}

/**
 * The contact discs of one clip: { discs: [{ first, last, leg, position }] }, one per contact
 * range of each foot point of report, placed where the point is on the range's first frame.
 */
export function contactDiscs(character, clip, report) {
  const discs = [];
  for (const p of report?.points ?? [])
    for (const [first, last] of p.ranges) {
      const position = pointAt(character, clip, p, first);
      if (position) discs.push({ first, last, leg: p.leg, point: p.name, position });
    }
  return discs;
}

/** The ankle path of each leg of report over a clip: [{ leg, positions: Float32Array #frames*3 }]. */
export function anklePaths(character, clip, report) {
  const all = character.asset.modelPositions(clip); // #frames*#J*3
  const J = character.info.jointNames.length;
  if (!all || !J) return [];
  const frames = all.length / (J * 3);
  return (report?.legs ?? []).flatMap((l, leg) => {
    const j = character.info.jointNames.indexOf(l.ankle);
    if (j < 0) return [];
    const positions = new Float32Array(frames * 3);
    for (let f = 0; f < frames; ++f) positions.set(all.subarray((f * J + j) * 3, (f * J + j) * 3 + 3), f * 3);
    return [{ leg, positions }];
  });
}

/** The discs and ankle paths of one clip of one character, in the scene. */
export class FootMarks {
  /** scene: the THREE scene; faint: drawn dimmer (the original beside the adapted). */
  constructor(scene, { faint = false } = {}) {
    this.scene = scene;
    this.faint = faint;
    this.group = new THREE.Group();
    this.group.name = faint ? 'foot marks (original)' : 'foot marks';
    this.group.renderOrder = 5;
    scene.add(this.group);
    this.discs = [];
    this.discMesh = null;
    this.trails = new THREE.Group();
    this.group.add(this.trails);
    this.showMarkers = false;
  }

  /** Rebuilds for clip `clip` of character with report's contacts (null: nothing). */
  set(character, clip, report) {
    this.clear();
    if (!character || !report) return;
    const size = (character.height() || 1.75) * DISC_RADIUS;
    this.discs = contactDiscs(character, clip, report);
    if (this.discs.length) {
      const geometry = new THREE.CircleGeometry(size, 24).rotateX(-Math.PI / 2);
      const material = new THREE.MeshBasicMaterial({ transparent: true, opacity: this.faint ? 0.45 : 0.85, depthWrite: false, side: THREE.DoubleSide });
      this.discMesh = new THREE.InstancedMesh(geometry, material, this.discs.length);
      this.discMesh.frustumCulled = false;
      this.discMesh.renderOrder = 5;
      this.discs.forEach((d, i) => this.discMesh.setColorAt(i, legColour(d.leg)));
      this.group.add(this.discMesh);
    }
    for (const { leg, positions } of anklePaths(character, clip, report)) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      const colour = legColour(leg);
      if (this.faint) colour.lerp(new THREE.Color(0x808080), 0.5);
      const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: this.faint ? 0.6 : 1, depthTest: false }));
      line.frustumCulled = false;
      line.renderOrder = 6;
      this.trails.add(line);
    }
  }

  /** Shows the discs of the contacts that hold frame `frame` (the others are not locked then). */
  setFrame(frame) {
    if (!this.discMesh) return;
    const f = Math.round(frame);
    const m = new THREE.Matrix4();
    let k = 0;
    this.discs.forEach((d, i) => {
      if (f < d.first || f > d.last) return;
      m.makeTranslation(d.position.x, d.position.y + DISC_LIFT, d.position.z);
      this.discMesh.setMatrixAt(k, m);
      this.discMesh.setColorAt(k++, legColour(this.discs[i].leg));
    });
    this.discMesh.count = k;
    this.discMesh.instanceMatrix.needsUpdate = true;
    if (this.discMesh.instanceColor) this.discMesh.instanceColor.needsUpdate = true;
  }

  /** markers: the discs; trails: the ankle paths. */
  setVisible({ markers, trails }) {
    if (this.discMesh) this.discMesh.visible = markers;
    this.trails.visible = trails;
  }

  /** Discs drawn at the last setFrame (for the browser tests). */
  get shownDiscs() {
    return this.discMesh?.visible ? this.discMesh.count : 0;
  }

  clear() {
    this.discs = [];
    if (this.discMesh) {
      this.group.remove(this.discMesh);
      this.discMesh.geometry.dispose();
      this.discMesh.material.dispose();
      this.discMesh.dispose();
      this.discMesh = null;
    }
    for (const l of [...this.trails.children]) {
      this.trails.remove(l);
      l.geometry.dispose();
      l.material.dispose();
    }
  }
}
