// The clip plane through a tet mesh: the surfaces are cut away on the plane's negative side and
// every tet the plane crosses is drawn whole, coloured by region, a measure or a field; or, with
// "only tets below", the tets whose measure is below a threshold, wherever they are.
MV.Clip = function (view3d, mesh) {
  this.view = view3d;
  this.mesh = mesh;           // description entry of the tet mesh
  this.enabled = false;
  this.normal = [0, 0, 1];
  this.position = 0;          // signed distance of the plane from the origin along the normal, mm
  this.colourBy = 'region';
  this.worst = false;
  this.threshold = 15;
  this.plane = new THREE.Plane(new THREE.Vector3(0, 0, 1), 0);
  this.object = null;
  this.shown = new Uint32Array(0);
};

// The colour-by choices: region, the shipped measures, then fields (vectors: magnitude and parts).
MV.Clip.prototype.choices = function () {
  var list = [{ id: 'region', name: 'region' }];
  this.mesh.measures.forEach(function (m) { list.push({ id: 'measure:' + m.name, name: m.name, entry: m }); });
  this.mesh.fields.forEach(function (f) {
    if (f.components === 1) list.push({ id: 'field:' + f.name, name: f.name, entry: f, component: -1 });
    else {
      list.push({ id: 'field:' + f.name + ':magnitude', name: f.name + ' magnitude', entry: f, component: -1 });
      for (var c = 0; c < Math.min(3, f.components); c++)
        list.push({ id: 'field:' + f.name + ':' + 'xyz'[c], name: f.name + ' ' + 'xyz'[c], entry: f, component: c });
    }
  });
  return list;
};

MV.Clip.prototype.tets = function () { return MV.array(this.mesh.tets); };
MV.Clip.prototype.points = function () { return MV.array(this.mesh.points); };
MV.Clip.prototype.regions = function () { return MV.array(this.mesh.region); };

MV.Clip.prototype.measure = function (name) {
  var entry = this.mesh.measures.filter(function (m) { return m.name === name; })[0];
  return entry ? MV.measureValues(entry) : null;
};

// Scalar values of a colour-by choice: per tet (cell) or per point, with their range.
MV.Clip.prototype.scalars = function (choice) {
  var raw = MV.measureValues(choice.entry), k = choice.entry.components;
  var values = raw;
  if (k > 1) {
    var n = raw.length / k;
    values = new Float32Array(n);
    for (var i = 0; i < n; i++) {
      if (choice.component >= 0) values[i] = raw[i * k + choice.component];
      else {
        var s = 0;
        for (var c = 0; c < k; c++) s += raw[i * k + c] * raw[i * k + c];
        values[i] = Math.sqrt(s);
      }
    }
  }
  var lo = Infinity, hi = -Infinity;
  for (var j = 0; j < values.length; j++) {
    if (values[j] < lo) lo = values[j];
    if (values[j] > hi) hi = values[j];
  }
  return { values: values, isPoint: choice.entry.association === 'point', lo: lo, hi: hi };
};

// Indices of the tets to draw: those crossing the plane, or those below the threshold.
MV.Clip.prototype.select = function () {
  var T = this.tets(), P = this.points(), R = this.regions(), nt = T.length / 4, out = [];
  var shown = {};  // hidden regions' tets are not drawn either
  MV.description.regions.forEach(function (r) { shown[r.label] = r.visible; });
  if (this.worst) {
    var m = this.measure('min_dihedral');
    for (var t = 0; t < nt; t++) if (m[t] < this.threshold && shown[R[t]]) out.push(t);
    return Uint32Array.from(out);
  }
  var np = P.length / 3, n = this.normal, c = this.position, side = new Int8Array(np);
  for (var p = 0; p < np; p++) side[p] = (n[0] * P[3 * p] + n[1] * P[3 * p + 1] + n[2] * P[3 * p + 2] - c) >= 0 ? 1 : 0;
  for (var q = 0; q < nt; q++) {
    var s = side[T[4 * q]] + side[T[4 * q + 1]] + side[T[4 * q + 2]] + side[T[4 * q + 3]];
    if (s > 0 && s < 4 && shown[R[q]]) out.push(q);
  }
  return Uint32Array.from(out);
};

// Point data colours the mesh's boundary too (a displacement is seen on the organ's surface, as in
// ParaView); cell data lives inside the tets and colours only the tets the clip shows.
MV.Clip.prototype.colourSurface = function (choice, field) {
  var key = field && field.isPoint ? choice.id : 'region';
  if (this.surfaceColouredBy === key) return;
  this.surfaceColouredBy = key;
  var attribute = null;
  if (key !== 'region') {
    var n = field.values.length, span = field.hi > field.lo ? field.hi - field.lo : 1;
    var colours = new Float32Array(3 * n), rgb = [0, 0, 0];
    for (var p = 0; p < n; p++) {
      MV.colourMap((field.values[p] - field.lo) / span, rgb);
      colours[3 * p] = rgb[0]; colours[3 * p + 1] = rgb[1]; colours[3 * p + 2] = rgb[2];
    }
    attribute = new THREE.BufferAttribute(colours, 3);
  }
  this.view.regionMeshes.forEach(function (r) {
    if (r.source.kind !== 'mesh' || r.source.index !== 0) return;
    var material = r.mesh.material, rgb = MV.labelRgb(r.label);
    if (attribute) r.mesh.geometry.setAttribute('color', attribute);
    else r.mesh.geometry.deleteAttribute('color');
    material.vertexColors = attribute ? THREE.VertexColors : THREE.NoColors;
    if (attribute) material.color.setRGB(1, 1, 1);
    else material.color.setRGB(rgb[0] / 255, rgb[1] / 255, rgb[2] / 255);
    material.needsUpdate = true;
  });
};

MV.Clip.prototype.update = function (choices) {
  if (this.object) {
    this.view.scene.remove(this.object);
    this.object.geometry.dispose();
    this.object = null;
  }
  var choice = choices.filter(function (c) { return c.id === this.colourBy; }, this)[0] || choices[0];
  var field = choice.id === 'region' ? null : this.scalars(choice);
  this.colourSurface(choice, field);
  if (!this.enabled) {
    this.view.setClipping([], false);
    if (field && field.isPoint) MV.showColourBar(choice.name, field.lo, field.hi);
    else MV.showColourBar(null);
    this.shown = new Uint32Array(0);
    return;
  }
  var n = new THREE.Vector3(this.normal[0], this.normal[1], this.normal[2]);
  this.plane.set(n, -this.position);
  this.view.setClipping(this.worst ? [] : [this.plane], this.worst);
  var ids = this.select();
  this.shown = ids;
  var T = this.tets(), P = this.points(), R = this.regions();
  var faces = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
  var position = new Float32Array(ids.length * 36), colour = new Float32Array(ids.length * 36);
  var span = field ? (field.hi > field.lo ? field.hi - field.lo : 1) : 1;
  var rgb = [0, 0, 0], at = 0;
  for (var i = 0; i < ids.length; i++) {
    var t = ids[i], tetColour = null;
    if (!field) {
      var c = MV.labelRgb(R[t]);
      tetColour = [c[0] / 255, c[1] / 255, c[2] / 255];
    } else if (!field.isPoint) {
      tetColour = MV.colourMap((field.values[t] - field.lo) / span, [0, 0, 0]);
    }
    for (var f = 0; f < 4; f++) {
      for (var v = 0; v < 3; v++) {
        var p = T[4 * t + faces[f][v]];
        position[at] = P[3 * p]; position[at + 1] = P[3 * p + 1]; position[at + 2] = P[3 * p + 2];
        var col = tetColour || MV.colourMap((field.values[p] - field.lo) / span, rgb);
        colour[at] = col[0]; colour[at + 1] = col[1]; colour[at + 2] = col[2];
        at += 3;
      }
    }
  }
  var geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(position, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colour, 3));
  geometry.computeBoundingSphere();
  var material = new THREE.MeshPhongMaterial({
    vertexColors: THREE.VertexColors, flatShading: true, specular: 0x000000, shininess: 0, side: THREE.DoubleSide
  });
  this.object = new THREE.Mesh(geometry, material);
  this.view.scene.add(this.object);
  if (field) MV.showColourBar(choice.name, field.lo, field.hi);
  else MV.showColourBar(null);
};

// The tet drawn at a ray hit's face index.
MV.Clip.prototype.tetOfFace = function (faceIndex) { return this.shown[Math.floor(faceIndex / 4)]; };

// Everything known about tet t, as lines of text.
MV.Clip.prototype.describe = function (t) {
  // a compact page numbers tets along a space-filling curve; its points keep the file's numbers
  var compact = this.mesh.point_ids !== undefined, ids = compact ? MV.array(this.mesh.point_ids) : null;
  var lines = ['tet ' + t + (compact ? ' (page order)' : '') + '  region ' + MV.regionName(this.regions()[t])];
  var T = this.tets(), corners = [];
  for (var k = 0; k < 4; k++) corners.push(compact ? ids[T[4 * t + k]] : T[4 * t + k]);
  lines.push('points ' + corners.join(' '));
  var units = { min_dihedral: ' deg', max_dihedral: ' deg', volume: ' mm^3', alpha: '' };
  this.mesh.measures.forEach(function (m) {
    lines.push(m.name + ' ' + MV.formatNumber(MV.measureValues(m)[t]) + (units[m.name] || ''));
  });
  this.mesh.fields.forEach(function (f) {
    var v = MV.measureValues(f), k = f.components, parts = [];
    if (f.association === 'cell') {
      for (var c = 0; c < k; c++) parts.push(MV.formatNumber(v[t * k + c]));
      lines.push(f.name + ' ' + parts.join(' '));
      return;
    }
    var mean = [];
    for (var d = 0; d < k; d++) {
      mean[d] = 0;
      for (var q = 0; q < 4; q++) mean[d] += v[T[4 * t + q] * k + d] / 4;
    }
    lines.push(MV.fieldText(f.name, mean) + ' (mean of its points)');
  });
  return lines.join('\n');
};

// A field's value as text: its components, and for a vector its magnitude.
MV.fieldText = function (name, value) {
  var text = name + ' ' + value.map(MV.formatNumber).join(' ');
  if (value.length > 1) text += '  |' + name + '| ' + MV.formatNumber(Math.hypot.apply(null, value));
  return text;
};

// The point fields at a point of boundary triangle (a, b, c), interpolated linearly, as lines of text.
MV.Clip.prototype.describeAt = function (a, b, c, at) {
  var P = this.points(), lines = [];
  var corner = function (i) { return new THREE.Vector3(P[3 * i], P[3 * i + 1], P[3 * i + 2]); };
  var w = THREE.Triangle.getBarycoord(at, corner(a), corner(b), corner(c), new THREE.Vector3());
  this.mesh.fields.forEach(function (f) {
    if (f.association !== 'point') return;
    var v = MV.measureValues(f), k = f.components, value = [];
    for (var d = 0; d < k; d++) value.push(w.x * v[a * k + d] + w.y * v[b * k + d] + w.z * v[c * k + d]);
    lines.push(MV.fieldText(f.name, value) + ' (at the point)');
  });
  return lines.join('\n');
};
