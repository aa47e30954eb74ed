// Pre-roll parameters (SAUCE D5.9 §5.3, §5.2), read by the page's pre-roll view, its sliders and the
// link codec. shape picks the built-in example shapes (the tube's bend and twist shape its target);
// the rest is the timing and the route: wasm/js/preroll.mjs (createPreroll options frames, hold, settle,
// ease, align; frame(f, method)) or the rig route of wasm/js/autorig.mjs (rigPreroll, keys key poses).
export default {
  group: 'preroll',
  label: 'Pre-roll',
  params: [
    { name: 'frames', default: 24, min: 2, max: 240, step: 1, unit: 'frames', help: 'Pre-roll length N: frame 0 is the aligned neutral, frame N the target' },
    { name: 'shape', default: 'tube', options: ['tube', 'mannequin', 'file'], help: 'Shapes: the tube straight into bent and twisted, the mannequin from its rest pose into the first frame of its walk, or a neutral and a target loaded from files (not carried by a link)' },
    { name: 'method', default: 'poisson', options: ['poisson', 'linear', 'rig'], help: 'Route: Poisson shape interpolation, linear vertex blending to compare, or the auto-rig route (skeleton from the neutral, key poses, skinning; human shapes only)' },
    { name: 'compare', default: 'none', options: ['none', 'poisson', 'linear', 'rig'], help: 'Show a second route beside the first (+X), same frame and colour scale' },
    { name: 'ease', default: 'smooth', options: ['smooth', 'linear'], help: 'Timing from the neutral to the target: ease in/out or constant speed' },
    { name: 'hold', default: 0, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames the neutral is held at the start (must stay below N)' },
    { name: 'settle', default: 0, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames at the end over which the pre-roll slows to rest at the target, as a cloth settles (Poisson and linear routes; left out while a shot\'s velocity is matched, which meets the shot moving)' },
    { name: 'endFrame', default: 0, min: 0, max: 100000, step: 1, unit: 'frame', help: "Shot frame numbers: the number the target (the shot's first frame) carries on the timeline, the pre-roll counting up to it (1001: 1001−N … 1001, the shot on from 1001); 0 counts the pre-roll 0 … N, or −N … 0 into a shot" },
    { name: 'align', default: 'auto', options: ['auto', 'none', 'manual'], help: 'Rigidly align the neutral to the target first (Procrustes), not at all, or by the manual rotate / move / scale of the Pre-roll edits' },
    { name: 'intermediates', default: 'auto', options: ['auto', 'none'], help: 'Poisson route: where faces turn near π, pass through the proposed intermediate shape (the frame of the largest area deviation fitted rigidly; marked on the timeline), or leave it to you (Propose)' },
    { name: 'keys', default: 3, min: 2, max: 8, step: 1, unit: 'poses', help: 'Rig route: key poses from the neutral to the target (Pose Interpolate); Pose Fix edits them' },
    { name: 'shot', default: 'sample', options: ['sample', 'none', 'file'], help: "The shot after the pre-roll, on the timeline from frame 0: the sample's own (the mannequin's walk; the tube has none), none, or a GLB/glTF animation or OBJ sequence loaded from files (Shot: Load shot…; not carried by a link) or from a URL (Shot: shot URL; in the link)" },
    { name: 'match', default: true, help: "Velocity match: with a shot, the last frames of the pre-roll blend into the shot's first step instead of stopping at its first frame" },
    { name: 'matchFrames', default: 8, min: 2, max: 60, step: 1, unit: 'frames', help: 'Velocity match: frames before the shot over which its velocity is blended in (fewer when an intermediate shape or the hold is closer)' },
    { name: 'bend', default: 90, min: 0, max: 179, step: 1, unit: '°', help: 'Tube sample: bend of the target about a point at 30% of its length' },
    { name: 'twist', default: 90, min: -180, max: 180, step: 1, unit: '°', help: 'Tube sample: twist of the target, blended in between 30% and 70%' },
  ],
};
