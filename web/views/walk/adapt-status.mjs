// The walk view's progress: "adapting… <stage>" while a result is computed (data-stage for tests).
import './walk.css';

/** overlay: the element it goes in. Returns { show(stage), hide() }. */
export function createAdaptStatus(overlay) {
  const el = Object.assign(document.createElement('div'), { id: 'adapt-status', hidden: true });
  overlay.append(el);
  return {
    show(stage) {
      el.hidden = false;
      el.dataset.stage = stage;
      el.textContent = `adapting… ${stage === 'waiting' ? '' : stage}`.trim();
    },
    hide() {
      el.hidden = true;
      delete el.dataset.stage;
    },
  };
}
