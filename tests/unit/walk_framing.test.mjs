// The walk view's framing test (web/views/walk/framing.mjs): a camera is refused when the ground
// stands between it and the figure, as a stair riser ahead of the walk does.
import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { groundClear } from '../../web/views/walk/framing.mjs';

// A 1.8 m figure's padded bounds at the origin, and a riser 1 m high across z = 2 (faces ±z).
const figure = new THREE.Box3(new THREE.Vector3(-0.4, -0.3, -0.3), new THREE.Vector3(0.4, 2.1, 0.3));
const riser = new THREE.Mesh(new THREE.PlaneGeometry(6, 1).translate(0, 0.5, 2), new THREE.MeshBasicMaterial({ side: THREE.DoubleSide }));

describe('walk view framing', () => {
  it('refuses an eye behind a riser and takes one above it or from the side', () => {
    const clear = groundClear(riser);
    expect(clear({ position: [0, 0.6, 4] }, figure)).toBe(false); // the riser hides the figure's shins and middle
    expect(clear({ position: [0, 4, 3] }, figure)).toBe(true); // looking down over it
    expect(clear({ position: [4, 0.6, 0] }, figure)).toBe(true); // from the side
  });

  it('takes any eye without a ground', () => {
    expect(groundClear(null)({ position: [0, 0, 4] }, figure)).toBe(true);
  });
});
