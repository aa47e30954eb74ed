// Terrain adaptation parameters (SAUCE D5.9 §4.1), read by the walk view's sliders, the link
// codec, `rigless adapt --set terrain.name=value` and the adapt report. This table is their one
// definition: scripts/gen_params.mjs generates from it the C++ core's TerrainParams and the list
// its bindings convert with and its range checks use (`field` names the C++ member, a Vec3's
// component as "ray_direction.x"; `integer` marks an int; `enum` the C++ enum of an option).
// tests/unit/terrain.test.mjs compares the compiled table with this one field by field.
export default {
  group: 'terrain',
  label: 'Terrain adaptation',
  params: [
    { name: 'speedThreshold', field: 'speed_threshold', default: 0.5, min: 0.01, max: 10, step: 0.01, unit: 'm/s', help: 'A foot joint slower than this may be in contact' },
    { name: 'heightThreshold', field: 'height_threshold', default: 0.05, min: 0.001, max: 1, step: 0.001, unit: 'm', help: 'A foot joint lower than this over its own clearance may be in contact' },
    { name: 'medianWindow', field: 'median_window', integer: true, default: 5, min: 1, max: 61, step: 2, unit: 'frames', help: 'Median filter over the contact flags (odd); a contact shorter than half of it plus one frame and under 25 ms is dropped' },
    { name: 'floorLevel', field: 'floor_level', enum: 'FloorLevel', default: 'file', options: ['file', 'contacts', 'height'], help: "Level of the capture floor (its tilt is fitted to the contacts): the file's own y = 0, the lowest foot contact (clips exported with an offset root), or floorHeight" },
    { name: 'floorHeight', field: 'floor_height', default: 0, min: -100, max: 100, step: 0.005, unit: 'm', help: 'Capture floor level when floorLevel is height' },
    { name: 'rootHalflife', field: 'root_halflife', default: 0.15, min: 0, max: 2, step: 0.01, unit: 's', help: 'Half-life of the spring smoothing the projected root height (0 = none)' },
    { name: 'hipHalflife', field: 'hip_halflife', default: 0.1, min: 0, max: 2, step: 0.01, unit: 's', help: 'Smoothing of the hip correction: spring half-life across, width of the look-ahead ramp of its drop' },
    { name: 'blendIn', field: 'blend_in', integer: true, default: 8, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames blended into a foot contact, ending where the input foot slows under 0.15 m/s (at least this many; more when the contact moved the foot further than the input ankle travels in them)' },
    { name: 'blendOut', field: 'blend_out', integer: true, default: 8, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames blended out of a foot contact, starting where the input foot moves at 0.15 m/s or more (at least this many; more when the contact moved the foot further than the input ankle travels in them)' },
    { name: 'clearance', field: 'clearance', default: 0, min: 0, max: 0.5, step: 0.005, unit: 'm', help: 'Extra height kept over the ground while a foot is up' },
    { name: 'stretchMin', field: 'stretch_min', default: 0.98, min: 0.5, max: 1, step: 0.01, unit: '×', help: 'Leg bones may squash to this times their length' },
    { name: 'stretchMax', field: 'stretch_max', default: 1.03, min: 1, max: 2, step: 0.01, unit: '×', help: 'Leg bones may stretch to this times their length' },
    { name: 'balance', field: 'balance', default: true, help: 'Counter-balancing: shift the hips so the centre of mass (Winter segment masses) holds over the feet and leans into steps up' },
    { name: 'balanceGain', field: 'balance_gain', default: 0.08, min: 0, max: 2, step: 0.01, unit: 'm/m', help: 'Lean of the centre of mass along the walk per metre the root ground rises over the half second about a frame' },
    { name: 'forwardSpeed', field: 'forward_speed', default: 0, min: -10, max: 10, step: 0.05, unit: 'm/s', help: 'Speed along +Z added to in-place cycles so their feet plant (0: see autoForward)' },
    { name: 'autoForward', field: 'auto_forward', default: true, help: 'In-place cycles walk forward at the speed their supporting foot slides back' },
    { name: 'rayWindowAbove', field: 'ray_window_above', default: 0.5, min: 0, max: 10, step: 0.05, unit: 'm', help: 'Ground rays start this far above a joint (multi-level ground)' },
    { name: 'rayWindowBelow', field: 'ray_window_below', default: 3, min: 0.01, max: 100, step: 0.05, unit: 'm', help: 'Ground rays end this far below a joint' },
    { name: 'rayDirectionX', field: 'ray_direction.x', default: 0, min: -1, max: 1, step: 0.05, help: 'Ground ray direction, x' },
    { name: 'rayDirectionY', field: 'ray_direction.y', default: -1, min: -1, max: 1, step: 0.05, help: 'Ground ray direction, y (down by default)' },
    { name: 'rayDirectionZ', field: 'ray_direction.z', default: 0, min: -1, max: 1, step: 0.05, help: 'Ground ray direction, z' },
    { name: 'ikTolerance', field: 'ik_tolerance', default: 0.001, min: 0.00001, max: 0.1, step: 0.0005, unit: 'm', help: 'FABRIK stops when every ankle is this close to its target' },
    { name: 'ikIterations', field: 'ik_iterations', integer: true, default: 32, min: 1, max: 1000, step: 1, help: 'FABRIK iterations per frame' },
    { name: 'ikDeadlockStep', field: 'ik_deadlock_step', default: 0.1745329, min: 0.001, max: 6.2831853, step: 0.01, unit: 'rad', help: 'Turn of a stuck chain per deadlock restart' },
  ],
};
