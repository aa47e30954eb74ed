// The adapt report's quality figures as a small readout (top left, under the toolbar).
const ROWS = [
  ['maxDrift', 'foot slide in contact', 1000, 'mm'],
  ['maxSink', 'penetration', 1000, 'mm'],
  ['maxContactError', 'contact height error', 1000, 'mm'],
  ['rootAccelOutput', 'root Δ vertical speed', 1000, 'mm/f²'],
  ['rootAccelInput', '… input on flat', 1000, 'mm/f²'],
  ['crouchMedian', 'crouch (median)', 1000, 'mm'],
  ['crouchP95', 'crouch (95th pct)', 1000, 'mm'],
  ['kneeFlexionInputMedian', 'knee flexion in (median)', 1, '°'],
  ['kneeFlexionOutputMedian', 'knee flexion out (median)', 1, '°'],
  ['kneeFlexionOutputMax', 'knee flexion out (max)', 1, '°'],
  ['boneScaleMin', 'bone scale min', 1, '×'],
  ['boneScaleMax', 'bone scale max', 1, '×'],
  ['ikUnconvergedFrames', 'IK unconverged', 1, 'frames'],
];

/** Returns { update(report or null) }. */
export function createMetrics() {
  const root = document.createElement('table');
  root.id = 'metrics';
  Object.assign(root.style, { position: 'absolute', top: '44px', left: '10px', zIndex: 4, background: 'rgba(29,31,35,0.8)',
    font: '11px sans-serif', color: '#ccd', padding: '4px 8px', borderRadius: '4px', fontVariantNumeric: 'tabular-nums' });
  document.body.append(root);
  return {
    update(report) {
      root.hidden = !report;
      if (!report) return root.replaceChildren();
      const rows = ROWS.filter(([k]) => Number.isFinite(report.metrics?.[k])).map(([k, label, scale, unit]) => {
        const tr = document.createElement('tr');
        tr.dataset.metric = k;
        const v = report.metrics[k] * scale;
        tr.innerHTML = `<td>${label}</td><td style="text-align:right;padding-left:8px">${v.toFixed(unit === 'frames' ? 0 : unit === '°' ? 1 : 3)}</td><td>${unit}</td>`;
        return tr;
      });
      const total = Object.values(report.timings ?? {}).reduce((a, b) => a + b, 0);
      if (total > 0) {
        const tr = document.createElement('tr');
        tr.innerHTML = `<td>adapt time</td><td style="text-align:right;padding-left:8px">${total.toFixed(0)}</td><td>ms</td>`;
        rows.push(tr);
      }
      root.replaceChildren(...rows);
    },
  };
}
