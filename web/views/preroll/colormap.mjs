// The deviation colour map shared by the pre-roll mesh and its legend: relative face-area deviation
// 0 … SCALE_MAX mapped blue → green → yellow → red (values above SCALE_MAX stay red), so a Poisson and
// a linear sequence are compared on the same scale.
export const SCALE_MAX = 0.5;
const STOPS = [
  [0.0, [0.16, 0.32, 0.85]],
  [0.25, [0.1, 0.7, 0.75]],
  [0.5, [0.35, 0.8, 0.25]],
  [0.75, [0.95, 0.8, 0.15]],
  [1.0, [0.9, 0.15, 0.12]],
];

/** Linear RGB in [0, 1]^3 of a deviation value (non-finite values are shown as the maximum). */
export function deviationColour(value) {
  const x = Number.isFinite(value) ? Math.min(1, Math.max(0, value / SCALE_MAX)) : 1;
  let i = 1;
  while (i < STOPS.length - 1 && x > STOPS[i][0]) ++i;
  const [x0, c0] = STOPS[i - 1], [x1, c1] = STOPS[i];
  const t = (x - x0) / (x1 - x0);
  return [0, 1, 2].map((k) => c0[k] + (c1[k] - c0[k]) * t);
}

/** CSS linear-gradient of the map, left = 0, right = SCALE_MAX. */
export function cssGradient() {
  const css = (c) => `rgb(${c.map((v) => Math.round(v * 255)).join(',')})`;
  return `linear-gradient(to right, ${STOPS.map(([x, c]) => `${css(c)} ${x * 100}%`).join(', ')})`;
}
