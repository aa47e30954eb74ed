// Where the real test data lives, and a loud notice when it is absent (tests then skip by name).
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { join } from 'node:path';

export const dataDir = fileURLToPath(new URL('../../../shared/data/', import.meta.url));
export const hasData = existsSync(dataDir);
if (!hasData) console.warn(`\n*** ../shared/data is absent (${dataDir}): real-file tests are SKIPPED ***\n`);

export const dataPath = (rel) => join(dataDir, rel);
export const readData = (rel) => new Uint8Array(readFileSync(dataPath(rel)));

export const bvhFiles = [
  'mocap/cmu_02_01_walk.bvh',
  'mocap/cmu_02_03_run_jog_daz.bvh',
  'mocap/cmu_131_01_start_walk_stop.bvh',
  'mocap/cmu_49_04_run_leap.bvh',
];
export const gltfFiles = [
  'gltf/CesiumMan.glb',
  'gltf/Fox.glb',
  'gltf/Quaternius_robot.glb',
  'gltf/RiggedFigure.glb',
  'gltf/RiggedSimple.gltf',
];
