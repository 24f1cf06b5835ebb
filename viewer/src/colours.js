// Colours of the page: rope edges by tension (a ramp from the least to the most stressed edge)
// or by kind, knots by what the rope has done there.

// Low → high: blue, light blue, pale yellow, orange, red (ColorBrewer's RdYlBu, reversed).
const RAMP = ['#2c7bb6', '#abd9e9', '#ffffbf', '#fdae61', '#d7191c'];

function hexToRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

/** The ramp's colour at t in [0, 1], as a CSS hex string. */
export function rampColour(t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(x));
  const f = x - i;
  const a = hexToRgb(RAMP[i]);
  const b = hexToRgb(RAMP[i + 1]);
  const c = a.map((v, j) => Math.round(v + (b[j] - v) * f));
  return '#' + c.map((v) => v.toString(16).padStart(2, '0')).join('');
}

/** The ramp as a CSS linear-gradient, for the legend. */
export function rampGradient() {
  return `linear-gradient(to right, ${RAMP.join(', ')})`;
}

export const KIND_COLOURS = {
  key_loop: '#e6550d',
  assistant: '#3182bd',
  ending: '#31a354',
  reinforcement: '#756bb1',
};

export const KIND_NAMES = {
  key_loop: 'key loop',
  assistant: 'assistant curve',
  ending: 'ending (closes a loop)',
  reinforcement: 'reinforcement',
};

export const COLOURS = {
  surface: '#d8d2c8',
  background: '#eef1f4',
  ropeTodo: '#9aa3ab',
  ropeCurrent: '#ffd400',
  knot: '#37474f',
  knotTodo: '#8d969e',
  knotPinned: '#1e88e5',
  knotTied: '#2e7d32',
  anchor: '#ff3d00',
  sling: '#455a64',
  hook: '#263238',
  cog: '#111111',
};
