// What the walk view shows of its two clips, from the view parameters: the original (input) or the
// adapted one, the original's ghost over the adapted, the contact discs and ankle trails of each,
// or both side by side (compare: the left half the original, the right the adapted, one camera and
// one frame, so a tumble or a scrub moves both alike).
import { setGhost } from './ghost.mjs';
import { FootMarks } from './markers.mjs';

/** view: the Viewer (app/viewer.mjs). Returns { set(original, adapted, report, clip), apply(params, { active, showAdapted }), setFrame(frame), numbers }. */
export function createWalkDisplay(view) {
  const marks = { original: new FootMarks(view.scene, { faint: true }), adapted: new FootMarks(view.scene) };
  let original = null, adapted = null;
  let shown = { compare: false, ghost: false };

  /** What one picture shows: side 'original' | 'adapted' | 'both' (compare off: the toggle's side). */
  function show(side, p) {
    const mesh = p['view.showMesh'], skeleton = p['view.showSkeleton'];
    const ghost = p['view.ghost'] && side === 'adapted' && !!adapted;
    original?.setVisible({ mesh: mesh && (side === 'original' || ghost), skeleton: skeleton && (side === 'original' || ghost) });
    setGhost(original, ghost ? p['view.ghostOpacity'] : 0);
    adapted?.setVisible({ mesh: mesh && side === 'adapted', skeleton: skeleton && side === 'adapted' });
    marks.original.setVisible({ markers: p['view.markers'] && side === 'original', trails: p['view.trails'] });
    marks.adapted.setVisible({ markers: p['view.markers'] && side === 'adapted', trails: p['view.trails'] && !!adapted });
  }

  return {
    /** The characters shown (adapted null: none yet) and the adapt report whose contacts are drawn; clip: the original's. */
    set(originalCharacter, adaptedCharacter, report, clip) {
      original = originalCharacter;
      adapted = adaptedCharacter;
      marks.original.set(original, clip, report);
      marks.adapted.set(adapted, 0, report);
    },
    /** Shows params' choice; active: the walk view is the mode shown (else nothing of it is). */
    apply(params, { active, showAdapted }) {
      const compare = active && params['view.compare'] && !!adapted;
      shown = { compare, ghost: active && !compare && showAdapted && params['view.ghost'] && !!adapted };
      if (!active) {
        for (const c of [original, adapted]) c?.setVisible({ mesh: false, skeleton: false });
        for (const m of Object.values(marks)) m.setVisible({ markers: false, trails: false });
        view.split = null;
        return;
      }
      const side = showAdapted && adapted ? 'adapted' : 'original';
      show(side, params);
      view.split = compare ? [() => show('original', params), () => show('adapted', params)] : null;
    },
    setFrame(frame) {
      for (const m of Object.values(marks)) m.setFrame(frame);
    },
    /** For the browser tests: discs drawn now, compare and ghost on screen. */
    get numbers() {
      return { discs: { original: marks.original.shownDiscs, adapted: marks.adapted.shownDiscs }, ...shown };
    },
  };
}
