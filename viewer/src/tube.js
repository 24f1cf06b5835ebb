// A rope drawn as a tube through exactly the polyline's points (three's TubeGeometry samples a
// curve at even parameters and would cut the rope's corners), with frames carried along the
// rope by parallel transport so the tube does not twist.
import { BufferGeometry, Float32BufferAttribute, Vector3 } from 'three';

/**
 * @param {Vector3[]} points  the rope's centre line, at least 2 points
 * @param {number} radius
 * @param {number} radial     segments round the tube
 */
export function ropeTube(points, radius, radial = 8) {
  const pts = [];
  for (const p of points) if (!pts.length || p.distanceToSquared(pts[pts.length - 1]) > 1e-20) pts.push(p);
  if (pts.length < 2) pts.push(pts[0].clone().add(new Vector3(radius * 1e-3, 0, 0)));
  const n = pts.length;

  // Tangents: along each segment at the ends, the mean of both segments in between.
  const tangents = [];
  for (let i = 0; i < n; ++i) {
    const a = pts[Math.max(0, i - 1)];
    const b = pts[Math.min(n - 1, i + 1)];
    tangents.push(new Vector3().subVectors(b, a).normalize());
  }
  // A first normal perpendicular to the first tangent, then parallel transport.
  const t0 = tangents[0];
  const helper = Math.abs(t0.x) < 0.9 ? new Vector3(1, 0, 0) : new Vector3(0, 1, 0);
  let normal = new Vector3().crossVectors(t0, helper).normalize();
  const normals = [normal.clone()];
  for (let i = 1; i < n; ++i) {
    const prev = tangents[i - 1];
    const cur = tangents[i];
    const axis = new Vector3().crossVectors(prev, cur);
    const s = axis.length();
    if (s > 1e-9) {
      const angle = Math.atan2(s, prev.dot(cur));
      normal = normal.clone().applyAxisAngle(axis.divideScalar(s), angle);
    }
    // Keep it exactly perpendicular against round-off.
    normal.sub(cur.clone().multiplyScalar(normal.dot(cur))).normalize();
    normals.push(normal.clone());
  }

  const positions = new Float32Array(n * radial * 3);
  const vnormals = new Float32Array(n * radial * 3);
  const binormal = new Vector3();
  const dir = new Vector3();
  for (let i = 0; i < n; ++i) {
    binormal.crossVectors(tangents[i], normals[i]);
    for (let j = 0; j < radial; ++j) {
      const phi = (j / radial) * Math.PI * 2;
      dir.copy(normals[i]).multiplyScalar(Math.cos(phi)).addScaledVector(binormal, Math.sin(phi));
      const o = (i * radial + j) * 3;
      positions[o] = pts[i].x + radius * dir.x;
      positions[o + 1] = pts[i].y + radius * dir.y;
      positions[o + 2] = pts[i].z + radius * dir.z;
      vnormals[o] = dir.x;
      vnormals[o + 1] = dir.y;
      vnormals[o + 2] = dir.z;
    }
  }
  const index = [];
  for (let i = 0; i + 1 < n; ++i) {
    for (let j = 0; j < radial; ++j) {
      const a = i * radial + j;
      const b = i * radial + ((j + 1) % radial);
      const c = a + radial;
      const d = b + radial;
      index.push(a, b, c, b, d, c);  // counter-clockwise seen from outside
    }
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new Float32BufferAttribute(positions, 3));
  geometry.setAttribute('normal', new Float32BufferAttribute(vnormals, 3));
  geometry.setIndex(index);
  geometry.computeBoundingSphere();
  return geometry;
}

/** The point at fraction f of a polyline's length and the direction of travel there. */
export function pointAlong(points, f) {
  let total = 0;
  for (let i = 1; i < points.length; ++i) total += points[i].distanceTo(points[i - 1]);
  let want = total * f;
  for (let i = 1; i < points.length; ++i) {
    const len = points[i].distanceTo(points[i - 1]);
    if (want <= len || i === points.length - 1) {
      const t = len > 0 ? Math.min(1, want / len) : 0;
      return {
        point: points[i - 1].clone().lerp(points[i], t),
        direction: new Vector3().subVectors(points[i], points[i - 1]).normalize(),
      };
    }
    want -= len;
  }
  return { point: points[0].clone(), direction: new Vector3(1, 0, 0) };
}
