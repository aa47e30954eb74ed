// The walk view's framing test: the figure seen with no ground in the way. A preset's stairs or
// slope lie ahead along the walk, where the default view looks from, and a camera inside a riser
// or under a slope shows nothing but the ground (the skeleton, drawn on top, alone shows through).
import * as THREE from 'three';

const caster = new THREE.Raycaster();
const LOOKED_AT = [0.3, 0.5, 0.8]; // heights in the figure's bounds that must be in sight: shins, middle, head

/**
 * clear(camera, box) for viewer.characterFraming: no face of `ground` (a three.js Mesh, or null)
 * lies between the camera's eye and the figure's shins, middle and head, on the box's vertical axis.
 */
export function groundClear(ground) {
  return ({ position }, box) => {
    if (!ground) return true;
    ground.updateMatrixWorld();
    const eye = new THREE.Vector3().fromArray(position);
    const center = box.getCenter(new THREE.Vector3());
    return LOOKED_AT.every((t) => {
      const from = new THREE.Vector3(center.x, box.min.y + t * (box.max.y - box.min.y), center.z);
      const toEye = eye.clone().sub(from);
      caster.set(from, toEye.clone().normalize());
      caster.near = 0;
      caster.far = toEye.length();
      return caster.intersectObject(ground, false).length === 0;
    });
  };
}
