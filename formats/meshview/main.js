// The page: builds the views from the description, the controls, applies the initial state (the
// tool's options, overridden by URL hash parameters such as #view=axial&slice=12&clip=z&hide=2),
// then draws and says so: <html data-meshview="ready"> and the JSON summary in #meshview-summary.
MV.parameters = function () {
  var p = {};
  Object.keys(MV.description.initial || {}).forEach(function (k) { p[k] = MV.description.initial[k]; });
  location.hash.replace(/^#/, '').split('&').forEach(function (pair) {
    if (!pair) return;
    var eq = pair.indexOf('=');
    var key = decodeURIComponent(eq < 0 ? pair : pair.substr(0, eq));
    p[key] = eq < 0 ? '1' : decodeURIComponent(pair.substr(eq + 1));
  });
  return p;
};

MV.byId = function (id) { return document.getElementById(id); };

MV.start = function () {
  var d = MV.description, params = MV.parameters();
  if (String(params.picture) === '1' || params.picture === true) document.documentElement.classList.add('picture');
  // A fixed size for pictures: headless Chromium lays the page out in a viewport smaller than the
  // window it screenshots, so the size cannot come from the window.
  if (params.size !== undefined) {
    var wh = String(params.size).split('x').map(Number), app0 = MV.byId('app');
    app0.style.width = wh[0] + 'px';
    app0.style.height = wh[1] + 'px';
  }
  d.notes.forEach(function (note) {
    var div = document.createElement('div');
    div.textContent = note;
    MV.byId('notes').appendChild(div);
  });

  var hasVolume = d.volumes.length > 0, has3d = d.meshes.length + d.surfaces.length > 0;
  var app = MV.app = { view: null };
  var canvas2d = MV.byId('canvas2d'), canvas3d = MV.byId('canvas3d');

  // 3-D
  if (has3d) {
    app.v3 = new MV.View3d(canvas3d);
    d.surfaces.forEach(function (s, i) {
      app.v3.addBoundary(MV.array(s.points), MV.array(s.triangles), MV.array(s.region),
        s.other !== undefined ? MV.array(s.other) : null, { kind: 'surface', index: i });
    });
    d.meshes.forEach(function (m, i) {
      var b = m.boundary;
      app.v3.addBoundary(MV.array(m.points), MV.array(b.triangles), MV.array(b.region), MV.array(b.other),
        { kind: 'mesh', index: i, boundaryTet: b.tet });
    });
    if (d.meshes.length) app.clip = new MV.Clip(app.v3, d.meshes[0]);
  }
  // 2-D
  if (hasVolume) {
    app.v2 = new MV.View2d(canvas2d);
    app.v2.setVolumes(d.volumes.map(function (v) { return new MV.Volume(v); }));
    d.surfaces.forEach(function (s) {
      app.v2.addOutline(MV.array(s.points), MV.array(s.triangles), MV.array(s.region), s.other !== undefined ? MV.array(s.other) : null);
    });
    d.meshes.forEach(function (m) {
      app.v2.addOutline(MV.array(m.points), MV.array(m.boundary.triangles), MV.array(m.boundary.region), MV.array(m.boundary.other));
    });
  }

  MV.mark('geometry');
  MV.buildControls(app, params);
  var first = params.view || (has3d ? '3d' : 'axial');
  var parts = first.split('+');
  parts.forEach(function (part) {
    if (part === '3d' && !has3d) throw new Error('no mesh or surface to show in 3-D');
    if (part !== '3d' && !hasVolume) throw new Error('no volume to show in a ' + part + ' view');
    if (!(part in MV.views2d) && part !== '3d') throw new Error('unknown view ' + part);
  });
  if (parts.length > 2 || (parts.length === 2 && (parts[0] !== '3d' || parts[1] === '3d')))
    throw new Error('a split view is 3d+axial, 3d+coronal or 3d+sagittal, not ' + first);
  var sliceView = parts[parts.length - 1] in MV.views2d ? parts[parts.length - 1] : 'axial';
  if (has3d) {
    var b = d.bounds;
    app.v3.resize();
    app.v3.frame(b, [0, -1, 0], [0, 0, 1]);  // from the front (anterior is -y in LPS), superior up
  }
  if (hasVolume && params.slice !== undefined) app.v2.slice[sliceView] = Number(params.slice);
  else if (hasVolume && has3d) MV.sliceThroughMeshes(app, d);
  MV.applyParameters(app, params);
  MV.setView(app, first);
  MV.mark('first_draw');
  app.params = params;
  MV.started = true;
};

// After the first draw, everything having been read: the interior's controls, the parameters that
// need it, the scripted interaction, then the ready signal.
MV.finish = function () {
  if (!MV.started) return;
  MV.mark('interior');  // the parser has read the whole page
  try {
    var app = MV.app;
    MV.interiorReady = true;
    MV.byId('clip-controls').disabled = false;
    MV.applyClipParameters(app, app.params);
    MV.afterScript(app, app.params);
  } catch (error) {
    MV.fail(error);
  }
};

// Without a slice given, each view starts at the slice through the centre of the meshes' bounds:
// a tissue's mesh is seldom at the middle of its scan.
MV.sliceThroughMeshes = function (app, d) {
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  d.meshes.concat(d.surfaces).forEach(function (m) {
    var P = MV.array(m.points);
    for (var i = 0; i < P.length; i++) {
      lo[i % 3] = Math.min(lo[i % 3], P[i]);
      hi[i % 3] = Math.max(hi[i % 3], P[i]);
    }
  });
  var q = app.v2.base.toIndex((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  ['axial', 'coronal', 'sagittal'].forEach(function (name) {
    app.v2.slice[name] = Math.round(q[app.v2.base.layout(name).a]);
  });
};

MV.buildControls = function (app, params) {
  var d = MV.description;
  var buttons = MV.byId('view-buttons');
  var names = [];
  if (app.v3) names.push('3d');
  if (app.v2) names = names.concat(['axial', 'coronal', 'sagittal']);
  names.forEach(function (name) {
    var b = document.createElement('button');
    b.type = 'button';
    b.textContent = name === '3d' ? '3-D' : name;
    b.dataset.view = name;
    b.addEventListener('click', function () { MV.setView(app, name); });
    buttons.appendChild(b);
  });

  // regions, shared by both views
  var list = MV.byId('regions');
  d.regions.forEach(function (r) {
    var row = document.createElement('label');
    row.className = 'region';
    var box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.id = 'region-' + r.label;
    box.addEventListener('change', function () {
      r.visible = box.checked;
      MV.redraw(app);
    });
    var swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = r.colour;
    var name = document.createElement('span');
    name.textContent = r.name + ' (' + r.label + ')';
    var count = document.createElement('span');
    count.className = 'count';
    count.textContent = r.tets ? r.tets + ' tets' : r.triangles ? r.triangles + ' tri' : r.voxels + ' vox';
    row.appendChild(box); row.appendChild(swatch); row.appendChild(name); row.appendChild(count);
    list.appendChild(row);
  });

  if (app.v2) {
    MV.byId('slice-controls').hidden = false;
    var slider = MV.byId('slice');
    slider.addEventListener('input', function () {
      app.v2.slice[app.sliceView] = Number(slider.value);
      MV.redraw(app);
    });
    var base = app.v2.base;
    MV.byId('window-controls').hidden = base.isLabels;
    if (!base.isLabels) {
      var range = base.entry.range, span = Math.max(1e-12, range[1] - range[0]);
      var level = MV.byId('level'), width = MV.byId('width');
      var setWindow = function () {
        var l = range[0] + Number(level.value) / 1000 * span, w = Number(width.value) / 1000 * span;
        app.v2.window = [l - w / 2, l + w / 2];
        MV.redraw(app);
      };
      app.syncWindow = function () {
        level.value = Math.round(((app.v2.window[0] + app.v2.window[1]) / 2 - range[0]) / span * 1000);
        width.value = Math.max(1, Math.round((app.v2.window[1] - app.v2.window[0]) / span * 1000));
      };
      app.syncWindow();
      level.addEventListener('input', setWindow);
      width.addEventListener('input', setWindow);
    }
    MV.byId('overlay').addEventListener('change', function (e) { app.v2.showOverlay = e.target.checked; MV.redraw(app); });
    MV.byId('opacity').addEventListener('input', function (e) { app.v2.opacity = Number(e.target.value) / 100; MV.redraw(app); });
    MV.byId('outline').addEventListener('change', function (e) { app.v2.showOutline = e.target.checked; MV.redraw(app); });
    MV.attach2dMouse(app);
  }
  if (app.v3) {
    MV.byId('mesh-controls').hidden = false;
    MV.byId('reset').addEventListener('click', function () {
      app.v3.frame(MV.description.bounds, [0, -1, 0], [0, 0, 1]);
      MV.redraw(app);
    });
    MV.byId('wireframe').addEventListener('change', function (e) { app.v3.wireframe = e.target.checked; MV.redraw(app); });
    MV.attach3dMouse(app);
  }
  if (app.clip) {
    MV.byId('clip-controls').hidden = false;
    app.choices = app.clip.choices();
    var select = MV.byId('colour-by');
    app.choices.forEach(function (c) {
      var o = document.createElement('option');
      o.value = c.id;
      o.textContent = c.name;
      select.appendChild(o);
    });
    var onClip = function () { MV.readClipControls(app); MV.redraw(app); };
    ['clip', 'clip-axis', 'colour-by', 'worst'].forEach(function (id) { MV.byId(id).addEventListener('change', onClip); });
    ['clip-position', 'threshold', 'clip-nx', 'clip-ny', 'clip-nz'].forEach(function (id) { MV.byId(id).addEventListener('input', onClip); });
    MV.byId('clip-view').addEventListener('click', function () {
      var v = new THREE.Vector3();
      app.v3.camera.getWorldDirection(v);
      MV.byId('clip-axis').value = 'free';
      MV.byId('clip-nx').value = (-v.x).toFixed(3); MV.byId('clip-ny').value = (-v.y).toFixed(3); MV.byId('clip-nz').value = (-v.z).toFixed(3);
      onClip();
    });
  }
};

// The extent of the scene along n: the clip position slider's range.
MV.extent = function (n) {
  var b = MV.description.bounds, lo = Infinity, hi = -Infinity;
  for (var c = 0; c < 8; c++) {
    var x = b[c & 1 ? 3 : 0], y = b[c & 2 ? 4 : 1], z = b[c & 4 ? 5 : 2];
    var s = n[0] * x + n[1] * y + n[2] * z;
    lo = Math.min(lo, s); hi = Math.max(hi, s);
  }
  return [lo, hi];
};

MV.clipNormal = function () {
  var axis = MV.byId('clip-axis').value;
  MV.byId('clip-normal').hidden = axis !== 'free';
  if (axis === 'x') return [1, 0, 0];
  if (axis === 'y') return [0, 1, 0];
  if (axis === 'z') return [0, 0, 1];
  var n = [Number(MV.byId('clip-nx').value) || 0, Number(MV.byId('clip-ny').value) || 0, Number(MV.byId('clip-nz').value) || 0];
  var l = Math.hypot(n[0], n[1], n[2]);
  return l > 0 ? [n[0] / l, n[1] / l, n[2] / l] : [0, 0, 1];
};

MV.readClipControls = function (app) {
  var c = app.clip;
  c.enabled = MV.byId('clip').checked;
  c.normal = MV.clipNormal();
  var e = MV.extent(c.normal);
  c.position = e[0] + Number(MV.byId('clip-position').value) / 1000 * (e[1] - e[0]);
  MV.byId('clip-label').textContent = c.position.toFixed(2) + ' mm';
  c.colourBy = MV.byId('colour-by').value;
  c.worst = MV.byId('worst').checked;
  c.threshold = Number(MV.byId('threshold').value);
  if (c.enabled || c.worst) c.enabled = true;
  c.dirty = true;
};

// Sets the clip controls from a parameter: "z", "x@12.5" (mm along the axis), "0.3,0,1@-4", "off".
MV.setClipParameter = function (app, text) {
  if (!app.clip || text === undefined || text === null || text === 'off' || text === false) return;
  var parts = String(text).split('@'), axis = parts[0];
  if (axis === 'x' || axis === 'y' || axis === 'z') MV.byId('clip-axis').value = axis;
  else {
    var n = axis.split(',').map(Number);
    if (n.length !== 3 || n.some(isNaN)) throw new Error('clip: expected x, y, z or nx,ny,nz, got ' + axis);
    MV.byId('clip-axis').value = 'free';
    MV.byId('clip-nx').value = n[0]; MV.byId('clip-ny').value = n[1]; MV.byId('clip-nz').value = n[2];
  }
  var normal = MV.clipNormal(), e = MV.extent(normal);
  var position = parts.length > 1 ? Number(parts[1]) : (e[0] + e[1]) / 2;
  MV.byId('clip-position').value = Math.round((position - e[0]) / Math.max(1e-12, e[1] - e[0]) * 1000);
  MV.byId('clip').checked = true;
  MV.readClipControls(app);
  app.clip.position = position;  // exact, not the slider's step
  MV.byId('clip-label').textContent = position.toFixed(2) + ' mm';
  app.clipFromParameter = true;
};

MV.applyParameters = function (app, p) {
  if (p.hide !== undefined) String(p.hide).split(',').forEach(function (l) {
    var r = MV.regionByLabel[Number(l)];
    if (r) { r.visible = false; MV.byId('region-' + r.label).checked = false; }
  });
  if (app.v2) {
    if (p.overlay !== undefined) { app.v2.showOverlay = String(p.overlay) !== '0'; MV.byId('overlay').checked = app.v2.showOverlay; }
    if (p.outline !== undefined) { app.v2.showOutline = String(p.outline) !== '0'; MV.byId('outline').checked = app.v2.showOutline; }
    if (p.opacity !== undefined) { app.v2.opacity = Number(p.opacity); MV.byId('opacity').value = Math.round(app.v2.opacity * 100); }
    if (p.window !== undefined && !app.v2.base.isLabels) { app.v2.window = String(p.window).split(',').map(Number); app.syncWindow(); }
  }
  if (app.v3 && p.wireframe !== undefined) { app.v3.wireframe = String(p.wireframe) === '1'; MV.byId('wireframe').checked = app.v3.wireframe; }
  if (app.v3 && p.direction !== undefined) {
    var dir = String(p.direction).split(',').map(Number);
    var upv = Math.abs(dir[2]) > 0.9 * Math.hypot(dir[0], dir[1], dir[2]) ? [0, -1, 0] : [0, 0, 1];
    app.v3.frame(MV.description.bounds, dir, upv);
  }
};

// The parameters that need a mesh's interior (clip, colour, worst), once it has been read.
MV.applyClipParameters = function (app, p) {
  if (app.clip) {
    if (p.colour !== undefined) {
      // a vector's name alone means its magnitude
      var id = p.colour === 'region' ? 'region' : app.choices.filter(function (c) {
        return c.name === p.colour || c.id === p.colour || c.id === 'field:' + p.colour + ':magnitude';
      }).map(function (c) { return c.id; })[0];
      if (!id) throw new Error('colour: no measure or field named ' + p.colour);
      MV.byId('colour-by').value = id;
    }
    if (p.worst !== undefined) {
      MV.byId('worst').checked = true;
      MV.byId('threshold').value = p.worst;
      MV.byId('clip').checked = true;
      MV.readClipControls(app);
    }
    MV.setClipParameter(app, p.clip);
    if (app.clip.enabled) MV.readClipControlsKeepPosition(app);
    else if (p.colour !== undefined) MV.readClipControls(app);  // point data colours the surface
    if (app.clipFromParameter && !app.clip.worst && p.direction === undefined) {
      // look at the cut face: from the side that was cut away
      var n = app.clip.normal, up = Math.abs(n[2]) > 0.9 ? [0, -1, 0] : [0, 0, 1];
      app.v3.frame(MV.description.bounds, [-n[0], -n[1], -n[2]], up);
    }
  }
};

// Colour and threshold from the controls, keeping a position set exactly by a parameter.
MV.readClipControlsKeepPosition = function (app) {
  var position = app.clip.position;
  MV.readClipControls(app);
  if (app.clipFromParameter) app.clip.position = position;
};

MV.setView = function (app, name) {
  app.view = name;
  Array.prototype.forEach.call(document.querySelectorAll('#view-buttons button'), function (b) {
    b.classList.toggle('active', b.dataset.view === name);
  });
  var parts = name.split('+'), has3d = parts[0] === '3d', slice = parts[parts.length - 1];
  var has2d = slice !== '3d';
  document.documentElement.classList.toggle('split', parts.length === 2);
  MV.byId('canvas3d').style.display = has3d ? 'block' : 'none';
  MV.byId('canvas2d').style.display = has2d ? 'block' : 'none';
  MV.byId('slice').parentNode.hidden = !has2d;
  app.has3d = has3d;
  app.sliceView = has2d ? slice : null;
  if (has2d) {
    app.v2.viewName = slice;
    var L = app.v2.base.layout(slice), slider = MV.byId('slice');
    slider.max = L.na - 1;
    app.v2.slice[slice] = Math.max(0, Math.min(L.na - 1, app.v2.slice[slice]));
    slider.value = app.v2.slice[slice];
  }
  if (!has3d) MV.showColourBar(null);
  MV.redraw(app);
};

MV.redraw = function (app) {
  MV.redraws = (MV.redraws || 0) + 1;
  var stage = MV.byId('stage').getBoundingClientRect();
  MV.lastStageSize = stage.width + 'x' + stage.height;  // drawn at this size: no redraw on resize
  if (app.has3d) {
    app.v3.resize();
    app.v3.applyVisibility();
    if (app.clip && (app.clip.dirty || app.clip.enabled)) {
      app.clip.update(app.choices);
      app.clip.dirty = false;
    }
    app.v3.draw();
  }
  if (app.sliceView) {
    app.v2.resize();
    app.v2.draw();
    var L = app.v2.base.layout(app.sliceView);
    MV.byId('slice-label').textContent = app.v2.slice[app.sliceView] + ' / ' + (L.na - 1);
    if (app.v2.window) MV.byId('window-label').textContent = MV.formatNumber(app.v2.window[0]) + ' .. ' + MV.formatNumber(app.v2.window[1]);
  }
  MV.writeSummary(app);
};

MV.attach2dMouse = function (app) {
  var canvas = MV.byId('canvas2d'), drag = null;
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    if (e.ctrlKey) app.v2.zoom *= e.deltaY < 0 ? 1.15 : 1 / 1.15;
    else {
      var L = app.v2.base.layout(app.sliceView);
      app.v2.slice[app.sliceView] = Math.max(0, Math.min(L.na - 1, app.v2.slice[app.sliceView] + (e.deltaY < 0 ? 1 : -1)));
      MV.byId('slice').value = app.v2.slice[app.sliceView];
    }
    MV.redraw(app);
  }, { passive: false });
  canvas.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', function () { drag = null; });
  canvas.addEventListener('mousemove', function (e) {
    var r = canvas.getBoundingClientRect();
    if (drag) {
      app.v2.pan[0] += e.clientX - drag[0];
      app.v2.pan[1] += e.clientY - drag[1];
      drag = [e.clientX, e.clientY];
      MV.redraw(app);
    }
    var q = app.v2.probe(e.clientX - r.left, e.clientY - r.top);
    var text = '';
    if (q) {
      text = 'voxel ' + q.voxel.join(', ') + '\nworld (LPS) ' + q.world.map(function (x) { return x.toFixed(2); }).join(', ') + ' mm\n' +
        (app.v2.base.isLabels ? 'label ' + q.value + ' ' + MV.regionName(q.value) : 'value ' + MV.formatNumber(q.value));
      q.labels.forEach(function (l) { if (l !== 0 && !app.v2.base.isLabels) text += '\nlabel ' + l + ' ' + MV.regionName(l); });
    }
    MV.byId('cursor').textContent = text;
  });
};

MV.attach3dMouse = function (app) {
  var canvas = MV.byId('canvas3d'), start = null, planeDrag = null;
  // Capturing on the stage runs before OrbitControls' listener on the canvas.
  MV.byId('stage').addEventListener('mousedown', function (e) {
    start = [e.clientX, e.clientY];
    if (e.shiftKey && app.clip && app.clip.enabled && !app.clip.worst) {
      planeDrag = { y: e.clientY, position: app.clip.position };
      app.v3.controls.enabled = false;
    }
  }, true);
  window.addEventListener('mousemove', function (e) {
    if (!planeDrag) return;
    app.clip.position = planeDrag.position - (e.clientY - planeDrag.y) * app.v3.radius / 150;
    var ext = MV.extent(app.clip.normal);
    MV.byId('clip-position').value = Math.round((app.clip.position - ext[0]) / Math.max(1e-12, ext[1] - ext[0]) * 1000);
    MV.byId('clip-label').textContent = app.clip.position.toFixed(2) + ' mm';
    MV.redraw(app);
  });
  window.addEventListener('mouseup', function (e) {
    if (planeDrag) {
      planeDrag = null;
      app.v3.controls.enabled = true;
    } else if (start && e.target === canvas && Math.hypot(e.clientX - start[0], e.clientY - start[1]) < 3) {
      MV.pick(app, e.clientX, e.clientY);
    }
    start = null;
  });
};

MV.pick = function (app, x, y) {
  var r = MV.byId('canvas3d').getBoundingClientRect();
  var mouse = new THREE.Vector2((x - r.left) / r.width * 2 - 1, -(y - r.top) / r.height * 2 + 1);
  var ray = new THREE.Raycaster();
  ray.setFromCamera(mouse, app.v3.camera);
  var targets = [];
  if (app.clip && app.clip.object) targets.push(app.clip.object);
  app.v3.regionMeshes.forEach(function (m) { if (m.mesh.visible) targets.push(m.mesh); });
  var clipped = app.clip && app.clip.enabled && !app.clip.worst;
  var hits = ray.intersectObjects(targets).filter(function (h) {
    return h.object === (app.clip && app.clip.object) || !clipped || app.clip.plane.distanceToPoint(h.point) >= 0;
  });
  var text = '';
  if (hits.length) {
    var h = hits[0];
    if (app.clip && h.object === app.clip.object) text = app.clip.describe(app.clip.tetOfFace(h.faceIndex));
    else {
      var m = app.v3.regionMeshes.filter(function (q) { return q.mesh === h.object; })[0];
      var t = m.triangleIds[h.faceIndex];
      if (m.source.kind === 'mesh' && app.clip && m.source.index === 0) {
        text = 'boundary triangle ' + t + '\n' + app.clip.describe(MV.array(m.source.boundaryTet)[t]);
        var at = app.clip.describeAt(h.face.a, h.face.b, h.face.c, h.point);
        if (at) text += '\n' + at;
      }
      else text = 'triangle ' + t + '  region ' + MV.regionName(m.label);
    }
    text += '\nat ' + [h.point.x, h.point.y, h.point.z].map(function (v) { return v.toFixed(2); }).join(', ') + ' mm';
  }
  MV.byId('pick').textContent = text;
  app.lastPick = text;
  MV.writeSummary(app);
};

MV.writeSummary = function (app) {
  var d = MV.description, s = { points: 0, tets: 0, triangles: 0 };
  d.meshes.forEach(function (m) {
    s.points += MV.arrayCount(m.points) / 3;
    s.tets += MV.interiorReady ? MV.arrayCount(m.tets) / 4 : m.n_tets;  // the interior is read last
    s.triangles += MV.arrayCount(m.boundary.triangles) / 3;
  });
  d.surfaces.forEach(function (m) {
    s.points += MV.arrayCount(m.points) / 3;
    s.triangles += MV.arrayCount(m.triangles) / 3;
  });
  s.regions = d.regions.map(function (r) {
    return {
      label: r.label, name: r.name, colour: r.colour, visible: r.visible,
      count: r.tets || r.triangles || r.voxels, tets: r.tets, triangles: r.triangles, voxels: r.voxels
    };
  });
  if (d.volumes.length) {
    s.dimensions = d.volumes[0].size;
    s.volumes = d.volumes.map(function (v) { return { name: v.name, kind: v.kind, dimensions: v.size, spacing: v.spacing }; });
  }
  s.view = app.view;
  if (app.v2 && app.sliceView && app.v2.placed) {
    var P = app.v2.placed;
    s.slice = {
      view: app.sliceView, axis: P.layout.a, index: app.v2.slice[app.sliceView], count: P.layout.na, px_per_mm: P.scale,
      pixel_mm: [app.v2.base.spacing[P.layout.u], app.v2.base.spacing[P.layout.v]], origin_px: [P.x0, P.y0],
      size_px: [P.layout.nu * P.pw, P.layout.nv * P.ph], outline_segments: app.v2.segmentCount
    };
  }
  if (app.clip) {
    s.clip = {
      enabled: app.clip.enabled, normal: app.clip.normal, position: app.clip.position, colour: app.clip.colourBy,
      worst: app.clip.worst ? app.clip.threshold : null, tets_shown: app.clip.shown.length
    };
  }
  if (app.lastPick) s.pick = app.lastPick;
  if (MV.colourBar) s.colour_bar = MV.colourBar;
  s.notes = d.notes;
  s.timings = MV.timings;
  s.redraws = MV.redraws;
  MV.byId('meshview-summary').textContent = JSON.stringify(s);
  MV.byId('status').textContent = (s.tets ? s.tets + ' tets  ' : '') + (s.triangles ? s.triangles + ' triangles' : '') +
    (s.slice ? '  ' + s.slice.view + ' ' + s.slice.index + '/' + (s.slice.count - 1) : '');
};

// Scripted interaction for tests and pictures, after the first draw: toggle=L clicks a region's
// box, drag=dx,dy drags the 3-D view with the mouse (through OrbitControls, as a user would).
MV.afterScript = function (app, p) {
  if (p.toggle !== undefined) String(p.toggle).split(',').forEach(function (l) {
    var box = MV.byId('region-' + Number(l));
    if (box) box.click();
  });
  if (p.drag !== undefined && app.v3 && app.has3d) {
    var dxy = String(p.drag).split(',').map(Number), canvas = MV.byId('canvas3d'), r = canvas.getBoundingClientRect();
    var x = r.left + r.width / 2, y = r.top + r.height / 2, steps = 10;
    canvas.dispatchEvent(new MouseEvent('mousedown', { clientX: x, clientY: y, button: 0, bubbles: true }));
    for (var i = 1; i <= steps; i++)
      document.dispatchEvent(new MouseEvent('mousemove', { clientX: x + dxy[0] * i / steps, clientY: y + dxy[1] * i / steps, button: 0, bubbles: true }));
    document.dispatchEvent(new MouseEvent('mouseup', { clientX: x + dxy[0], clientY: y + dxy[1], button: 0, bubbles: true }));
  }
  if (p.pick !== undefined && app.v3) {
    var q = String(p.pick).split(',').map(Number), rr = MV.byId('canvas3d').getBoundingClientRect();
    MV.pick(app, rr.left + q[0] * rr.width, rr.top + q[1] * rr.height);
  }
  // Toggles and drags drew as they happened; draw again only for what the parameters changed (a
  // redraw of the frog's boundary is seconds of SwiftShader).
  if (app.clip && app.clip.dirty) MV.redraw(app);
  else MV.writeSummary(app);
  MV.detachArrays();
  MV.mark('ready');
  MV.writeSummary(app);
  document.documentElement.setAttribute('data-meshview', 'ready');
};

MV.fail = function (error) {
  document.documentElement.setAttribute('data-meshview', 'error');
  MV.byId('status').textContent = 'meshview: ' + error.message;
  MV.byId('meshview-summary').textContent = JSON.stringify({ error: String(error.message) });
  MV.started = false;
};

// Every array is read before the scripts (formats/meshview_page.cpp), so the interior's controls
// go live at once: a separate script after this one let Chromium render a frame in between, which
// for the frog was seconds of SwiftShader before the page was ready.
try {
  MV.start();
} catch (error) {
  MV.fail(error);
}
MV.finish();
// Headless browsers may size the window after the first layout: redraw whenever the stage changes.
MV.lastStageSize = '';
MV.onStageResize = function () {
  var r = MV.byId('stage').getBoundingClientRect(), size = r.width + 'x' + r.height;
  if (size === MV.lastStageSize || !MV.app || !MV.app.view) return;
  MV.lastStageSize = size;
  MV.redraw(MV.app);
};
window.addEventListener('resize', MV.onStageResize);
if (window.ResizeObserver) new ResizeObserver(MV.onStageResize).observe(MV.byId('stage'));
