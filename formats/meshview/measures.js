// Tet measures computed by the page, for compact pages (libcore/view/view_scene.h): the formulas
// of libcore/tetmesh/tet_quality.cpp (tetquality's numbers), in double precision from the points
// and what single precision lost of them (float32 alone moved the frog's smallest dihedral angle
// from 15.0 to 14.4 degrees). Entries marked "computed" get their values here, all four at once.
MV.computeMeasures = function (mesh) {
  var P32 = MV.array(mesh.points), T = MV.array(mesh.tets), n = T.length / 4;
  var P = new Float64Array(P32.length);
  if (mesh.point_residuals !== undefined) {
    var R = MV.array(mesh.point_residuals);
    for (var j = 0; j < P.length; j++) P[j] = P32[j] + R[j];
  } else {
    P.set(P32);
  }
  var minD = new Float32Array(n), maxD = new Float32Array(n), alpha = new Float32Array(n), volume = new Float32Array(n);
  var degrees = 180 / Math.PI, nx = [0, 0, 0, 0], ny = [0, 0, 0, 0], nz = [0, 0, 0, 0], len = [0, 0, 0, 0];
  for (var t = 0; t < n; t++) {
    var o = 3 * T[4 * t], i1 = 3 * T[4 * t + 1], i2 = 3 * T[4 * t + 2], i3 = 3 * T[4 * t + 3];
    var ax = P[i1] - P[o], ay = P[i1 + 1] - P[o + 1], az = P[i1 + 2] - P[o + 2];
    var bx = P[i2] - P[o], by = P[i2 + 1] - P[o + 1], bz = P[i2 + 2] - P[o + 2];
    var cx = P[i3] - P[o], cy = P[i3 + 1] - P[o + 1], cz = P[i3 + 2] - P[o + 2];
    var a2 = ax * ax + ay * ay + az * az, b2 = bx * bx + by * by + bz * bz, c2 = cx * cx + cy * cy + cz * cz;
    var e3 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay) + (bz - az) * (bz - az);
    var e4 = (cx - ax) * (cx - ax) + (cy - ay) * (cy - ay) + (cz - az) * (cz - az);
    var e5 = (cx - bx) * (cx - bx) + (cy - by) * (cy - by) + (cz - bz) * (cz - bz);
    var lmin2 = Math.min(a2, b2, c2, e3, e4, e5), lmax2 = Math.max(a2, b2, c2, e3, e4, e5), lmax = Math.sqrt(lmax2);
    // b x c, c x a, a x b
    var px = by * cz - bz * cy, py = bz * cx - bx * cz, pz = bx * cy - by * cx;
    var qx = cy * az - cz * ay, qy = cz * ax - cx * az, qz = cx * ay - cy * ax;
    var rx = ay * bz - az * by, ry = az * bx - ax * bz, rz = ax * by - ay * bx;
    var det = ax * px + ay * py + az * pz;  // 6 V
    volume[t] = det / 6;
    if (!(Math.abs(det) > 1e-12 * lmax2 * lmax) || lmin2 === 0) {  // degenerate, as tetquality says
      minD[t] = 0; maxD[t] = 180; alpha[t] = 0;
      continue;
    }
    // area vectors of the faces opposite each corner
    nx[1] = -px; ny[1] = -py; nz[1] = -pz;
    nx[2] = -qx; ny[2] = -qy; nz[2] = -qz;
    nx[3] = -rx; ny[3] = -ry; nz[3] = -rz;
    nx[0] = px + qx + rx; ny[0] = py + qy + ry; nz[0] = pz + qz + rz;
    var areaSum = 0;
    for (var k = 0; k < 4; k++) {
      len[k] = Math.sqrt(nx[k] * nx[k] + ny[k] * ny[k] + nz[k] * nz[k]);
      areaSum += len[k];
    }
    // every pair of faces meets at one edge: the dihedral angle there is 180 - the normals' angle
    var lo = 180, hi = 0;
    for (var f = 0; f < 3; f++) {
      for (var g = f + 1; g < 4; g++) {
        var ux = ny[f] * nz[g] - nz[f] * ny[g], uy = nz[f] * nx[g] - nx[f] * nz[g], uz = nx[f] * ny[g] - ny[f] * nx[g];
        var angle = 180 - Math.atan2(Math.sqrt(ux * ux + uy * uy + uz * uz), nx[f] * nx[g] + ny[f] * ny[g] + nz[f] * nz[g]) * degrees;
        if (angle < lo) lo = angle;
        if (angle > hi) hi = angle;
      }
    }
    minD[t] = lo;
    maxD[t] = hi;
    var rIn = Math.abs(det) / areaSum;
    var sx = a2 * px + b2 * qx + c2 * rx, sy = a2 * py + b2 * qy + c2 * ry, sz = a2 * pz + b2 * qz + c2 * rz;
    var rCirc = Math.sqrt(sx * sx + sy * sy + sz * sz) / (2 * Math.abs(det));
    alpha[t] = 3 * rIn / rCirc;
  }
  var computed = { min_dihedral: minD, max_dihedral: maxD, alpha: alpha, volume: volume };
  mesh.measures.forEach(function (m) { if (computed[m.name]) m.values = computed[m.name]; });
};
