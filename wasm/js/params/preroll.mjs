// Pre-roll parameters (SAUCE D5.9 §5.3), read by the page's pre-roll view, its sliders and the link
// codec. The tube sample's bend and twist shape the built-in target; the rest is the timing and the
// method of wasm/js/preroll.mjs (createPreroll options frames, hold, ease, align; frame(f, method)).
export default {
  group: 'preroll',
  label: 'Pre-roll',
  params: [
    { name: 'frames', default: 24, min: 2, max: 240, step: 1, unit: 'frames', help: 'Pre-roll length N: frame 0 is the aligned neutral, frame N the target' },
    { name: 'method', default: 'poisson', options: ['poisson', 'linear'], help: 'Poisson shape interpolation, or linear vertex blending to compare' },
    { name: 'ease', default: 'smooth', options: ['smooth', 'linear'], help: 'Timing from the neutral to the target: ease in/out or constant speed' },
    { name: 'hold', default: 0, min: 0, max: 120, step: 1, unit: 'frames', help: 'Frames the neutral is held at the start (must stay below N)' },
    { name: 'align', default: 'auto', options: ['auto', 'none'], help: 'Rigidly align the neutral to the target first (Procrustes), or not' },
    { name: 'bend', default: 90, min: 0, max: 179, step: 1, unit: '°', help: 'Tube sample: bend of the target about a point at 30% of its length' },
    { name: 'twist', default: 90, min: -180, max: 180, step: 1, unit: '°', help: 'Tube sample: twist of the target, blended in between 30% and 70%' },
  ],
};
