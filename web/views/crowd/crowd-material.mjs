// The crowd's material: a Lambert material whose vertex shader skins each instance from the bone
// texture (pose-texture.mjs) instead of a THREE.Skeleton. Per instance: the agent's slot in the
// texture, its start offset (frames) and its colour; per frame the page sets only `crowdFrame`.
// The shader picks the agent's clip frame as layout.mjs agentFrame does, blends the two stored
// frames around it (position lerp, rotation nlerp: pose-pack.mjs poseAt; far agents take the frame
// below) and multiplies by the mesh's inverse bind matrices (a texture of #J*4 texels).
import * as THREE from 'three';

const PARS = /* glsl */ `
uniform highp sampler2D crowdPose;
uniform highp sampler2D crowdBind;
uniform float crowdFrame, crowdLoop, crowdFrames;
uniform int crowdJoints, crowdWidth, crowdRows, crowdStored, crowdStride;
attribute float agentSlot;
attribute float agentOffset;
attribute vec3 agentColour;
attribute vec4 skinIndex;
attribute vec4 skinWeight;
varying vec3 vAgentColour;

vec4 crowdTexel(int slot, int t) {
  return texelFetch(crowdPose, ivec2(t % crowdWidth, slot * crowdRows + t / crowdWidth), 0);
}
mat4 crowdBone(int slot, int k0, int k1, float t, int j) {
  int a = (k0 * crowdJoints + j) * 2, b = (k1 * crowdJoints + j) * 2;
  vec3 p = mix(crowdTexel(slot, a).xyz, crowdTexel(slot, b).xyz, t);
  vec4 q0 = crowdTexel(slot, a + 1), q1 = crowdTexel(slot, b + 1);
  vec4 q = normalize(mix(q0, dot(q0, q1) < 0.0 ? -q1 : q1, t));
  float x2 = q.x + q.x, y2 = q.y + q.y, z2 = q.z + q.z;
  float xx = q.x * x2, xy = q.x * y2, xz = q.x * z2, yy = q.y * y2, yz = q.y * z2, zz = q.z * z2;
  float wx = q.w * x2, wy = q.w * y2, wz = q.w * z2;
  mat4 world = mat4(
    1.0 - (yy + zz), xy + wz, xz - wy, 0.0,
    xy - wz, 1.0 - (xx + zz), yz + wx, 0.0,
    xz + wy, yz - wx, 1.0 - (xx + yy), 0.0,
    p, 1.0);
#ifdef CROWD_RIGID
  return world;
#else
  mat4 bind = mat4(texelFetch(crowdBind, ivec2(j * 4, 0), 0), texelFetch(crowdBind, ivec2(j * 4 + 1, 0), 0),
                   texelFetch(crowdBind, ivec2(j * 4 + 2, 0), 0), texelFetch(crowdBind, ivec2(j * 4 + 3, 0), 0));
  return world * bind;
#endif
}
`;

const SKIN_BASE = /* glsl */ `
  vAgentColour = agentColour;
  int crowdSlot = int(agentSlot + 0.5);
  float crowdLast = crowdFrames - 1.0, crowdLocal = crowdFrame - agentOffset;
  float crowdF = (crowdLast <= 0.0 || crowdLocal <= 0.0) ? 0.0 : (crowdLoop > 0.5 ? mod(crowdLocal, crowdLast) : min(crowdLocal, crowdLast));
  float crowdS = crowdF / float(crowdStride);
  int crowdK0 = min(int(floor(crowdS)), crowdStored - 1), crowdK1 = min(crowdK0 + 1, crowdStored - 1);
  float crowdT = crowdS - floor(crowdS);
#ifndef CROWD_BLEND
  crowdT = 0.0; // the nearest stored frame below: far agents, half the texture reads
  crowdK1 = crowdK0;
#endif
#ifdef CROWD_RIGID
  mat4 crowdSkin = crowdBone(crowdSlot, crowdK0, crowdK1, crowdT, int(skinIndex.x + 0.5));
#else
  mat4 crowdSkin = skinWeight.x * crowdBone(crowdSlot, crowdK0, crowdK1, crowdT, int(skinIndex.x + 0.5));
  if (skinWeight.y > 0.0) crowdSkin += skinWeight.y * crowdBone(crowdSlot, crowdK0, crowdK1, crowdT, int(skinIndex.y + 0.5));
  if (skinWeight.z > 0.0) crowdSkin += skinWeight.z * crowdBone(crowdSlot, crowdK0, crowdK1, crowdT, int(skinIndex.z + 0.5));
  if (skinWeight.w > 0.0) crowdSkin += skinWeight.w * crowdBone(crowdSlot, crowdK0, crowdK1, crowdT, int(skinIndex.w + 0.5));
#endif
`;

/**
 * uniforms: shared { crowdPose, crowdFrame, … } objects (the drawing's); bind: this mesh's DataTexture;
 * rigid: every vertex on one joint with an identity inverse bind (the capsule bodies); blend: between
 * frames (the near agents) rather than the stored frame below.
 */
export function crowdMaterial(uniforms, bind, { rigid, blend }) {
  const material = new THREE.MeshLambertMaterial({ side: THREE.DoubleSide });
  material.defines = { ...(rigid && { CROWD_RIGID: '' }), ...(blend && { CROWD_BLEND: '' }) };
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms, { crowdBind: { value: bind } });
    shader.vertexShader = shader.vertexShader
      .replace('#include <skinning_pars_vertex>', PARS)
      .replace('#include <skinbase_vertex>', SKIN_BASE)
      .replace('#include <skinnormal_vertex>', 'objectNormal = mat3(crowdSkin) * objectNormal;')
      .replace('#include <skinning_vertex>', 'transformed = (crowdSkin * vec4(transformed, 1.0)).xyz;');
    shader.fragmentShader = shader.fragmentShader
      .replace('#include <common>', '#include <common>\nvarying vec3 vAgentColour;')
      .replace('#include <color_fragment>', 'diffuseColor.rgb *= vAgentColour;');
  };
  material.customProgramCacheKey = () => `rigless-crowd${rigid ? '-rigid' : ''}${blend ? '-blend' : ''}`;
  return material;
}

/** Inverse bind matrices (#J*16 column-major, or null: identity) as a #J*4 × 1 float texture. */
export function bindTexture(inverseBind, joints) {
  const data = new Float32Array(joints * 16);
  for (let j = 0; j < joints; ++j) {
    if (inverseBind) data.set(inverseBind.subarray(j * 16, j * 16 + 16), j * 16);
    else for (let k = 0; k < 4; ++k) data[j * 16 + k * 5] = 1;
  }
  const t = new THREE.DataTexture(data, joints * 4, 1, THREE.RGBAFormat, THREE.FloatType);
  t.needsUpdate = true;
  return t;
}
