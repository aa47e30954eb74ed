// The colour map's legend and the deviation readout, a small box over the view (bottom left).
import { SCALE_MAX, cssGradient } from './colormap.mjs';
import './preroll.css';

/** parent: the element to add the legend to. Returns { element, setVisible(bool), update(readout) }. */
export function createLegend(parent) {
  const el = document.createElement('div');
  el.id = 'preroll-legend';
  el.hidden = true;
  el.innerHTML = `
    <div>face area deviation (relative)</div>
    <div class="bar" style="background:${cssGradient()}"></div>
    <div class="ticks"><span>0</span><span>${SCALE_MAX / 2}</span><span>≥ ${SCALE_MAX}</span></div>
    <div id="preroll-readout"></div>
    <div id="preroll-compare"></div>
    <div id="preroll-warning" hidden></div>`;
  parent.append(el);
  const readout = el.querySelector('#preroll-readout');
  const compare = el.querySelector('#preroll-compare');
  const warning = el.querySelector('#preroll-warning');
  const fmt = (x) => (Number.isFinite(x) ? x.toFixed(3) : '–');
  return {
    element: el,
    setVisible(v) {
      el.hidden = !v;
    },
    /**
     * { method, frame, frameP95, sequenceP95, volumeDeviationMax, routes: { name: { p95, volumeDeviationMax } | null },
     *   warning: text or '' }
     */
    update(r) {
      readout.textContent = `${r.method}: frame ${r.frame} p95 ${fmt(r.frameP95)} · sequence p95 ${fmt(r.sequenceP95)} · volume ±${fmt(100 * r.volumeDeviationMax)}%`;
      const routes = Object.entries(r.routes ?? {}).filter(([, v]) => v);
      compare.textContent = routes.map(([name, v]) => `${name} ${fmt(v.p95)} / ±${fmt(100 * v.volumeDeviationMax)}%`).join(' · ');
      compare.title = 'Each route: sequence p95 of the face area deviation / largest enclosed-volume deviation';
      warning.textContent = r.warning ?? '';
      warning.hidden = !r.warning;
    },
  };
}
