// The ghost of the original in the crowd: for each agent drawn with the full mesh (the nearest),
// the input clip as translucent lines, placed as the core's placeClip places it (layout.mjs agentPoint: turned
// about the walk's start and moved to the agent) but not adapted, so the ground's effect shows as
// the gap between the ghost and the agent.
import * as THREE from 'three';
import { agentFrame, agentPoint } from './layout.mjs';

const GHOST_COLOUR = 0x8fb8ff;

export class CrowdGhost {
  /**
   * scene: the THREE scene; parents: #J; input: Float32Array #frames*#J*3 model positions of the
   * input clip; walk: { start: [x, z], heading } of the clip (as layoutCrowd's); capacity: agents drawn.
   */
  constructor(scene, parents, input, walk, capacity) {
    this.parents = parents;
    this.input = input;
    this.walk = walk;
    this.frames = input.length / (parents.length * 3);
    this.bones = [];
    parents.forEach((p, j) => p >= 0 && this.bones.push([p, j]));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(1, capacity * this.bones.length * 6)), 3));
    g.setDrawRange(0, 0);
    this.lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: GHOST_COLOUR, transparent: true, depthWrite: false }));
    this.lines.name = 'crowd ghost';
    this.lines.frustumCulled = false;
    this.lines.renderOrder = 8;
    this.lines.visible = false;
    this.scene = scene;
    scene.add(this.lines);
    this.shown = 0;
  }

  /** Draws the ghosts of `agents[i]` for i in `near` at timeline frame `frame`, or none (opacity 0). */
  update(near, agents, frame, loop, opacity) {
    this.lines.visible = opacity > 0 && near.length > 0;
    this.shown = this.lines.visible ? near.length : 0;
    if (!this.lines.visible) return;
    this.lines.material.opacity = opacity;
    const out = this.lines.geometry.attributes.position.array, J = this.parents.length;
    let k = 0;
    for (const i of near) {
      const a = agents[i];
      const f = Math.round(agentFrame(frame, a.offset, this.frames, loop));
      for (const [p, j] of this.bones)
        for (const joint of [p, j]) {
          const q = (f * J + joint) * 3;
          const [x, z] = agentPoint(a, this.walk, this.input[q], this.input[q + 2]);
          out[k++] = x;
          out[k++] = this.input[q + 1];
          out[k++] = z;
        }
    }
    this.lines.geometry.attributes.position.needsUpdate = true;
    this.lines.geometry.setDrawRange(0, k / 3);
  }

  dispose() {
    this.scene.remove(this.lines);
    this.lines.geometry.dispose();
    this.lines.material.dispose();
  }
}
