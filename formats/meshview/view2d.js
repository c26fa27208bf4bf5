// 2-D views: axial, coronal and sagittal slices of the first volume (the first scan, else the first
// label map), label maps as an overlay, the meshes' boundaries cut by the slice plane drawn over it.
// Geometry follows the volume's header: world = origin + direction * diag(spacing) * index (LPS mm).
// A view shows the voxel plane closest to its patient plane, with patient left on the screen's right
// (radiological convention), anterior up in axial views and superior up in the others.
MV.views2d = {
  // world axis of the normal; world axis and sign of the screen's right and down; edge letters
  axial: { normal: 2, right: [0, 1], down: [1, 1], letters: ['R', 'L', 'A', 'P'] },
  coronal: { normal: 1, right: [0, 1], down: [2, -1], letters: ['R', 'L', 'S', 'I'] },
  sagittal: { normal: 0, right: [1, 1], down: [2, -1], letters: ['A', 'P', 'S', 'I'] }
};

MV.Volume = function (entry) {
  this.entry = entry;
  this.size = entry.size;
  this.spacing = entry.spacing;
  this.origin = entry.origin;
  this.direction = entry.direction;
  this.isLabels = entry.kind === 'labels';
  var n = this.size[0] * this.size[1] * this.size[2];
  // Decoded when a slice is first drawn or probed: a 3-D first view of the frog need not wait for
  // its 32 million voxels.
  var decoded = null, labels = this.isLabels;
  Object.defineProperty(this, 'values', {
    get: function () {
      if (!decoded) decoded = labels ? MV.decodeRuns(MV.array(entry.values), MV.array(entry.lengths), n) : MV.array(entry.values);
      return decoded;
    }
  });
  this.strides = [1, this.size[0], this.size[0] * this.size[1]];
  // M = direction * diag(spacing) and its inverse, row-major
  var d = this.direction, s = this.spacing;
  this.m = [d[0] * s[0], d[1] * s[1], d[2] * s[2], d[3] * s[0], d[4] * s[1], d[5] * s[2], d[6] * s[0], d[7] * s[1], d[8] * s[2]];
  this.mInverse = MV.invert3(this.m);
};

MV.invert3 = function (m) {
  var a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7], i = m[8];
  var A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
  var det = a * A + b * B + c * C;
  return [A / det, -(b * i - c * h) / det, (b * f - c * e) / det, B / det, (a * i - c * g) / det, -(a * f - c * d) / det,
    C / det, -(a * h - b * g) / det, (a * e - b * d) / det];
};

MV.Volume.prototype.toWorld = function (i, j, k) {
  var m = this.m, o = this.origin;
  return [o[0] + m[0] * i + m[1] * j + m[2] * k, o[1] + m[3] * i + m[4] * j + m[5] * k, o[2] + m[6] * i + m[7] * j + m[8] * k];
};

MV.Volume.prototype.toIndex = function (x, y, z) {
  var n = this.mInverse, o = this.origin;
  x -= o[0]; y -= o[1]; z -= o[2];
  return [n[0] * x + n[1] * y + n[2] * z, n[3] * x + n[4] * y + n[5] * z, n[6] * x + n[7] * y + n[8] * z];
};

// Which voxel axes a view shows: a (across slices), u (screen right), v (screen down), with signs.
MV.Volume.prototype.layout = function (viewName) {
  var view = MV.views2d[viewName], d = this.direction;
  var axes = [0, 1, 2];
  function best(worldAxis, among) {
    var pick = among[0];
    among.forEach(function (c) { if (Math.abs(d[worldAxis * 3 + c]) > Math.abs(d[worldAxis * 3 + pick])) pick = c; });
    return pick;
  }
  var a = best(view.normal, axes);
  var rest = axes.filter(function (c) { return c !== a; });
  var u = best(view.right[0], rest);
  var v = rest[0] === u ? rest[1] : rest[0];
  return {
    a: a, u: u, v: v,
    su: Math.sign(d[view.right[0] * 3 + u]) * view.right[1] >= 0 ? 1 : -1,
    sv: Math.sign(d[view.down[0] * 3 + v]) * view.down[1] >= 0 ? 1 : -1,
    nu: this.size[u], nv: this.size[v], na: this.size[a],
    letters: view.letters
  };
};

MV.View2d = function (canvas) {
  this.canvas = canvas;
  this.ctx = canvas.getContext('2d');
  this.base = null;
  this.overlays = [];
  this.viewName = 'axial';
  this.slice = {};
  this.zoom = 1;
  this.pan = [0, 0];
  this.showOverlay = true;
  this.opacity = 0.5;
  this.showOutline = true;
  this.outlines = [];  // per mesh: {triangles, region, other, points (continuous base index)}
  this.offscreen = document.createElement('canvas');
};

MV.View2d.prototype.setVolumes = function (volumes) {
  var images = volumes.filter(function (v) { return !v.isLabels; });
  var labels = volumes.filter(function (v) { return v.isLabels; });
  this.base = images.length ? images[0] : labels[0];
  this.overlays = labels;
  if (!this.base.isLabels) {
    var w = this.base.entry.window;
    this.window = [w[0], w[1]];
  }
  var self = this;
  ['axial', 'coronal', 'sagittal'].forEach(function (name) {
    self.slice[name] = Math.floor(self.base.layout(name).na / 2);
  });
};

// Boundary triangles of a mesh or surface, for the outline (points mapped to the base's voxel index).
MV.View2d.prototype.addOutline = function (points, triangles, region, other) {
  var n = points.length / 3, index = new Float32Array(points.length), base = this.base;
  for (var p = 0; p < n; p++) {
    var q = base.toIndex(points[3 * p], points[3 * p + 1], points[3 * p + 2]);
    index[3 * p] = q[0]; index[3 * p + 1] = q[1]; index[3 * p + 2] = q[2];
  }
  this.outlines.push({ points: index, triangles: triangles, region: region, other: other });
};

MV.View2d.prototype.resize = function () {
  var r = this.canvas.getBoundingClientRect();
  this.canvas.width = Math.max(1, Math.round(r.width));
  this.canvas.height = Math.max(1, Math.round(r.height));
};

// Screen placement of the current slice: pixels per mm and the image's top-left corner.
MV.View2d.prototype.placement = function () {
  var L = this.base.layout(this.viewName), s = this.base.spacing;
  var wMm = L.nu * s[L.u], hMm = L.nv * s[L.v];
  var scale = Math.min(this.canvas.width / wMm, this.canvas.height / hMm) * this.zoom;
  return {
    layout: L, scale: scale, pw: s[L.u] * scale, ph: s[L.v] * scale,
    x0: (this.canvas.width - wMm * scale) / 2 + this.pan[0], y0: (this.canvas.height - hMm * scale) / 2 + this.pan[1]
  };
};

// Voxel index (i, j, k) under slice pixel (x, y).
MV.View2d.prototype.voxelAt = function (L, x, y, k) {
  var ijk = [0, 0, 0];
  ijk[L.u] = L.su > 0 ? x : L.nu - 1 - x;
  ijk[L.v] = L.sv > 0 ? y : L.nv - 1 - y;
  ijk[L.a] = k;
  return ijk;
};

MV.View2d.prototype.renderSlice = function (L, k) {
  var base = this.base, nu = L.nu, nv = L.nv;
  this.offscreen.width = nu;
  this.offscreen.height = nv;
  var octx = this.offscreen.getContext('2d');
  var image = octx.createImageData(nu, nv), px = image.data;
  var st = base.strides, values = base.values;
  var lo = base.isLabels ? 0 : this.window[0], span = base.isLabels ? 1 : Math.max(1e-12, this.window[1] - this.window[0]);
  var overlayAlpha = this.overlays.length && this.showOverlay ? (base.isLabels ? 1 : this.opacity) : 0;
  var self = this;
  var maps = this.overlays.map(function (o) { return self.overlayMap(o); });
  for (var y = 0; y < nv; y++) {
    for (var x = 0; x < nu; x++) {
      var ijk = this.voxelAt(L, x, y, k);
      var grey = base.isLabels ? 0 : Math.max(0, Math.min(255, (values[ijk[0] + st[0] * 0 + st[1] * ijk[1] + st[2] * ijk[2]] - lo) / span * 255));
      var r = grey, g = grey, b = grey;
      if (overlayAlpha > 0) {
        for (var o = 0; o < maps.length; o++) {
          var label = maps[o](ijk);
          if (label !== 0 && MV.labelVisible(label)) {
            var c = MV.labelRgb(label);
            r = r * (1 - overlayAlpha) + c[0] * overlayAlpha;
            g = g * (1 - overlayAlpha) + c[1] * overlayAlpha;
            b = b * (1 - overlayAlpha) + c[2] * overlayAlpha;
          }
        }
      }
      var at = 4 * (y * nu + x);
      px[at] = r; px[at + 1] = g; px[at + 2] = b; px[at + 3] = 255;
    }
  }
  octx.putImageData(image, 0, 0);
};

// The label of overlay `o` at the base's voxel ijk: the same voxel when the grids agree, else the
// overlay's voxel nearest to the base voxel's centre.
MV.View2d.prototype.overlayMap = function (o) {
  var base = this.base;
  var same = o === base || (o.size.join() === base.size.join() &&
    o.m.every(function (x, i) { return Math.abs(x - base.m[i]) < 1e-6; }) &&
    o.origin.every(function (x, i) { return Math.abs(x - base.origin[i]) < 1e-6; }));
  var st = o.strides, values = o.values, size = o.size;
  if (same) return function (ijk) { return values[ijk[0] + st[1] * ijk[1] + st[2] * ijk[2]]; };
  return function (ijk) {
    var w = base.toWorld(ijk[0], ijk[1], ijk[2]);
    var q = o.toIndex(w[0], w[1], w[2]);
    var i = Math.round(q[0]), j = Math.round(q[1]), k = Math.round(q[2]);
    if (i < 0 || j < 0 || k < 0 || i >= size[0] || j >= size[1] || k >= size[2]) return 0;
    return values[i + st[1] * j + st[2] * k];
  };
};

// Segments where the boundary triangles cross the slice plane (index a = k), in slice pixels.
MV.View2d.prototype.outlineSegments = function (L, k) {
  var segments = [];
  this.outlines.forEach(function (m) {
    var P = m.points, T = m.triangles, nt = T.length / 3;
    var a = L.a, u = L.u, v = L.v;
    for (var t = 0; t < nt; t++) {
      if (!MV.labelVisible(m.region[t]) && !(m.other && m.other[t] >= 0 && MV.labelVisible(m.other[t]))) continue;
      var i0 = 3 * T[3 * t], i1 = 3 * T[3 * t + 1], i2 = 3 * T[3 * t + 2];
      var d0 = P[i0 + a] - k, d1 = P[i1 + a] - k, d2 = P[i2 + a] - k;
      var s0 = d0 >= 0, s1 = d1 >= 0, s2 = d2 >= 0;
      if (s0 === s1 && s1 === s2) continue;
      var ends = [];
      var edge = function (ia, da, ib, db) {
        var f = da / (da - db);
        ends.push(P[ia + u] + f * (P[ib + u] - P[ia + u]), P[ia + v] + f * (P[ib + v] - P[ia + v]));
      };
      if (s0 !== s1) edge(i0, d0, i1, d1);
      if (s1 !== s2) edge(i1, d1, i2, d2);
      if (s2 !== s0) edge(i2, d2, i0, d0);
      for (var e = 0; e < 4; e += 2) {
        segments.push(L.su > 0 ? ends[e] : L.nu - 1 - ends[e], L.sv > 0 ? ends[e + 1] : L.nv - 1 - ends[e + 1]);
      }
    }
  });
  return segments;
};

MV.View2d.prototype.draw = function () {
  var ctx = this.ctx, P = this.placement(), L = P.layout;
  var k = this.slice[this.viewName];
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#000';
  ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
  this.renderSlice(L, k);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(this.offscreen, P.x0, P.y0, L.nu * P.pw, L.nv * P.ph);
  this.segmentCount = 0;
  if (this.showOutline && this.outlines.length) {
    var s = this.outlineSegments(L, k);
    ctx.strokeStyle = '#ffe600';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (var i = 0; i < s.length; i += 4) {
      ctx.moveTo(P.x0 + (s[i] + 0.5) * P.pw, P.y0 + (s[i + 1] + 0.5) * P.ph);
      ctx.lineTo(P.x0 + (s[i + 2] + 0.5) * P.pw, P.y0 + (s[i + 3] + 0.5) * P.ph);
    }
    ctx.stroke();
    this.segmentCount = s.length / 4;
  }
  ctx.fillStyle = '#9cf';
  ctx.font = '13px sans-serif';
  var W = this.canvas.width, H = this.canvas.height;
  ctx.textAlign = 'left'; ctx.fillText(L.letters[0], 6, H / 2);
  ctx.textAlign = 'right'; ctx.fillText(L.letters[1], W - 6, H / 2);
  ctx.textAlign = 'center'; ctx.fillText(L.letters[2], W / 2, 16); ctx.fillText(L.letters[3], W / 2, H - 6);
  this.placed = P;
};

// What is under canvas point (px, py): voxel, world position, value and labels, or null.
MV.View2d.prototype.probe = function (px, py) {
  var P = this.placed;
  if (!P) return null;
  var L = P.layout;
  var x = Math.floor((px - P.x0) / P.pw), y = Math.floor((py - P.y0) / P.ph);
  if (x < 0 || y < 0 || x >= L.nu || y >= L.nv) return null;
  var ijk = this.voxelAt(L, x, y, this.slice[this.viewName]);
  var base = this.base, st = base.strides;
  var result = { voxel: ijk, world: base.toWorld(ijk[0], ijk[1], ijk[2]), value: base.values[ijk[0] + st[1] * ijk[1] + st[2] * ijk[2]] };
  var self = this;
  result.labels = this.overlays.map(function (o) { return self.overlayMap(o)(ijk); });
  return result;
};
