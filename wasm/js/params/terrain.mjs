// Terrain adaptation parameters (SAUCE D5.9 §4.1), read by the walk view's sliders, the link
// codec, `rigless adapt --set terrain.name=value` and the adapt report. The C++ core's
// TerrainParams (wasm/src/terrain/params.h) mirrors these defaults; a unit test keeps them equal.
export default {
  group: 'terrain',
  label: 'Terrain adaptation',
  params: [
    { name: 'speedThreshold', default: 0.5, min: 0.01, max: 10, step: 0.01, unit: 'm/s', help: 'A foot joint slower than this may be in contact' },
    { name: 'heightThreshold', default: 0.05, min: 0.001, max: 1, step: 0.001, unit: 'm', help: 'A foot joint lower than this over its own clearance may be in contact' },
    { name: 'medianWindow', default: 5, min: 1, max: 61, step: 2, unit: 'frames', help: 'Median filter over the contact flags (odd); a contact shorter than half of it plus one frame and under 25 ms is dropped' },
    { name: 'floorLevel', default: 'file', options: ['file', 'contacts', 'height'], help: "Level of the capture floor (its tilt is fitted to the contacts): the file's own y = 0, the lowest foot contact (clips exported with an offset root), or floorHeight" },
    { name: 'floorHeight', default: 0, min: -100, max: 100, step: 0.005, unit: 'm', help: 'Capture floor level when floorLevel is height' },
    { name: 'rootHalflife', default: 0.15, min: 0, max: 2, step: 0.01, unit: 's', help: 'Half-life of the spring smoothing the projected root height (0 = none)' },
    { name: 'hipHalflife', default: 0.1, min: 0, max: 2, step: 0.01, unit: 's', help: 'Smoothing of the hip correction: spring half-life across, width of the look-ahead ramp of its drop' },
    { name: 'blendIn', default: 8, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames blended into a foot contact, ending where the input foot slows under 0.15 m/s (at least this many; more when the contact moved the foot further than the input ankle travels in them)' },
    { name: 'blendOut', default: 8, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames blended out of a foot contact, starting where the input foot moves at 0.15 m/s or more (at least this many; more when the contact moved the foot further than the input ankle travels in them)' },
    { name: 'clearance', default: 0, min: 0, max: 0.5, step: 0.005, unit: 'm', help: 'Extra height kept over the ground while a foot is up' },
    { name: 'stretchMin', default: 0.98, min: 0.5, max: 1, step: 0.01, unit: '×', help: 'Leg bones may squash to this times their length' },
    { name: 'stretchMax', default: 1.03, min: 1, max: 2, step: 0.01, unit: '×', help: 'Leg bones may stretch to this times their length' },
    { name: 'balance', default: true, help: 'Counter-balancing: shift the hips so the centre of mass (Winter segment masses) holds over the feet and leans into steps up' },
    { name: 'balanceGain', default: 0.08, min: 0, max: 2, step: 0.01, unit: 'm/m', help: 'Lean of the centre of mass along the walk per metre the root ground rises over the half second about a frame' },
    { name: 'forwardSpeed', default: 0, min: -10, max: 10, step: 0.05, unit: 'm/s', help: 'Speed along +Z added to in-place cycles so their feet plant (0: see autoForward)' },
    { name: 'autoForward', default: true, help: 'In-place cycles walk forward at the speed their supporting foot slides back' },
    { name: 'rayWindowAbove', default: 0.5, min: 0, max: 10, step: 0.05, unit: 'm', help: 'Ground rays start this far above a joint (multi-level ground)' },
    { name: 'rayWindowBelow', default: 3, min: 0.01, max: 100, step: 0.05, unit: 'm', help: 'Ground rays end this far below a joint' },
    { name: 'rayDirectionX', default: 0, min: -1, max: 1, step: 0.05, help: 'Ground ray direction, x' },
    { name: 'rayDirectionY', default: -1, min: -1, max: 1, step: 0.05, help: 'Ground ray direction, y (down by default)' },
    { name: 'rayDirectionZ', default: 0, min: -1, max: 1, step: 0.05, help: 'Ground ray direction, z' },
    { name: 'ikTolerance', default: 0.001, min: 0.00001, max: 0.1, step: 0.0005, unit: 'm', help: 'FABRIK stops when every ankle is this close to its target' },
    { name: 'ikIterations', default: 32, min: 1, max: 1000, step: 1, help: 'FABRIK iterations per frame' },
    { name: 'ikDeadlockStep', default: 0.1745329, min: 0.001, max: 6.2831853, step: 0.01, unit: 'rad', help: 'Turn of a stuck chain per deadlock restart' },
  ],
};
