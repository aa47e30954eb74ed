// View parameters: how the page shows the content. They change no data, only the display.
export default {
  group: 'view',
  label: 'View',
  params: [
    { name: 'speed', default: 1, min: 0.05, max: 4, step: 0.05, unit: '×', help: 'Playback speed relative to the clip fps' },
    { name: 'showMesh', default: true, help: 'Draw the (skinned) mesh' },
    { name: 'showSkeleton', default: true, help: 'Draw the skeleton as lines from each joint to its parent' },
    { name: 'follow', default: false, help: 'Camera follows the root joint across the ground' },
  ],
};
