// View parameters: how the page shows the content. They change no data, only the display.
export default {
  group: 'view',
  label: 'View',
  params: [
    { name: 'speed', default: 1, min: 0.05, max: 4, step: 0.05, unit: '×', help: 'Playback speed relative to the clip fps' },
    { name: 'showMesh', default: true, help: 'Draw the (skinned) mesh' },
    { name: 'showSkeleton', default: true, help: 'Draw the skeleton as lines from each joint to its parent' },
    { name: 'follow', default: false, help: 'Camera follows the root joint across the ground' },
    { name: 'ghost', default: false, help: 'Walk and crowd views: draw the original (input) clip translucent over the adapted one (key G)' },
    { name: 'ghostOpacity', default: 0.35, min: 0.05, max: 1, step: 0.05, help: 'Opacity of the ghost of the original' },
    { name: 'markers', default: false, help: 'Walk view: a disc on the ground where each foot point is locked during a contact, coloured by foot (key M)' },
    { name: 'trails', default: false, help: 'Walk view: the ankle paths of the original (thin, faint) and the adapted clip (key T)' },
    { name: 'compare', default: false, help: 'Walk view: original | adapted side by side, same camera and frame (key C)' },
  ],
};
