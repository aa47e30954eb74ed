// A character drawn as a ghost: its meshes in one translucent tint that writes no depth (the figure
// drawn with it shows through), its skeleton faded. Used for the original clip over the adapted one.
import * as THREE from 'three';

const GHOST_COLOUR = 0x8fb8ff;

/**
 * Shows character as a ghost of the given opacity (0 < opacity ≤ 1), or as itself (opacity 0).
 * The ghost materials are made once per mesh and kept in its userData (Character.dispose frees them).
 */
export function setGhost(character, opacity) {
  if (!character) return;
  const on = opacity > 0;
  for (const mesh of character.meshes.children) {
    const u = mesh.userData;
    u.solid ??= mesh.material;
    if (on) {
      u.ghost ??= new THREE.MeshBasicMaterial({ color: GHOST_COLOUR, transparent: true, depthWrite: false, side: THREE.DoubleSide });
      u.ghost.opacity = opacity;
      mesh.material = u.ghost;
    } else mesh.material = u.solid;
  }
  for (const o of character.skeleton?.children ?? []) o.material.opacity = on ? Math.min(1, opacity * 1.5) : 1;
  character.ghost = on;
}
