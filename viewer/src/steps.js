// The assembly read as steps, worded as assembly.md words them (src/assembly/instructions.cpp):
// step 0 starts at the start knot, step i (1..N) lays the circuit's i-th edge.

const fixed = (x, digits) => Number(x).toFixed(digits);

/** Number of steps after the start (the circuit's edges). */
export function stepCount(assembly) {
  return assembly ? assembly.steps.length : 0;
}

/** The sentence of step k (0 = the start). */
export function stepText(assembly, k) {
  if (k === 0) {
    return `Start at knot ${assembly.start_knot}, the highest knot (the one reached first from above). ` +
      `Leave ${fixed(assembly.end_allowance_m, 1)} m of rope free and pin the rope there.`;
  }
  const s = assembly.steps[k - 1];
  let text = `From knot ${s.from}, lay ${fixed(s.length_m, 2)} m along edge ${s.edge} (${s.kind}) to knot ${s.to}. `;
  if (s.last) return text + 'Twist the rope round its first pass there, pull tight, and join the two ends: the net is closed.';
  text += s.ties_knot ? 'Twist round the first pass, pull tight, remove the pin \u2014 knot tied. '
                      : 'Pin the rope here (first pass). ';
  return text + `Turn ${s.turn}.`;
}

/** The label under the view: "Step k of N: ..." */
export function stepLabel(assembly, k) {
  return `Step ${k} of ${stepCount(assembly)}: ${stepText(assembly, k)}`;
}

/**
 * What the rope has done by the end of step k: for each knot how often the rope has passed it
 * (0 not yet, 1 pinned, 2 tied), which edges are laid, and the knot the step reaches.
 */
export function stateAt(assembly, k, knotCount, edgeCount) {
  const passes = new Array(knotCount).fill(0);
  const laid = new Array(edgeCount).fill(false);
  passes[assembly.start_knot] = 1;
  for (let i = 0; i < k; ++i) {
    const s = assembly.steps[i];
    passes[s.to] = Math.min(2, passes[s.to] + 1);
    laid[s.edge] = true;
  }
  const current = k === 0 ? null : assembly.steps[k - 1];
  return { passes, laid, current, knot: current ? current.to : assembly.start_knot };
}
