// The pre-roll mesh in the scene: one frame's positions, each face coloured by its relative area
// deviation. Faces do not share vertices here (flat per-face colour and normal): #F*3 drawn vertices.
import * as THREE from 'three';
import { deviationColour } from './colormap.mjs';

export class PrerollMesh {
  /** triangles: Uint32Array #F*3 indexing the shapes' vertices. */
  constructor(triangles) {
    this.triangles = triangles;
    const n = triangles.length * 3;
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(n), 3));
    this.geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(n), 3));
    this.material = new THREE.MeshStandardMaterial({ vertexColors: true, flatShading: true, roughness: 0.7, metalness: 0, side: THREE.DoubleSide });
    this.object = new THREE.Mesh(this.geometry, this.material);
    this.object.name = 'pre-roll mesh';
  }

  /** positions: Float32Array #V*3 of one frame; faceDeviation: Float32Array #F. */
  show(positions, faceDeviation) {
    const pos = this.geometry.attributes.position.array;
    const col = this.geometry.attributes.color.array;
    const tri = this.triangles;
    for (let f = 0; f < tri.length / 3; ++f) {
      const c = deviationColour(faceDeviation[f]);
      for (let k = 0; k < 3; ++k) {
        const v = tri[3 * f + k], o = 9 * f + 3 * k;
        pos[o] = positions[3 * v];
        pos[o + 1] = positions[3 * v + 1];
        pos[o + 2] = positions[3 * v + 2];
        col[o] = c[0];
        col[o + 1] = c[1];
        col[o + 2] = c[2];
      }
    }
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.attributes.color.needsUpdate = true;
    this.geometry.computeVertexNormals();
    this.geometry.computeBoundingBox();
    this.geometry.computeBoundingSphere();
  }

  dispose() {
    this.object.removeFromParent();
    this.geometry.dispose();
    this.material.dispose();
  }
}
