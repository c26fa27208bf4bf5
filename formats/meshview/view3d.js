// The 3-D view: surfaces and tet-mesh boundaries, one three.js mesh per region (interfaces belong
// to both regions, flipped for the one they face), flat shaded so facets show; orbit, zoom, pan.
MV.View3d = function (canvas) {
  this.canvas = canvas;
  this.renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
  this.renderer.setClearColor(0x1d1f21);
  this.renderer.localClippingEnabled = true;
  this.scene = new THREE.Scene();
  this.camera = new THREE.PerspectiveCamera(30, 1, 0.1, 1e5);
  this.scene.add(this.camera);
  this.scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  var light = new THREE.DirectionalLight(0xffffff, 0.6);
  light.position.set(0.3, 0.4, 1);
  this.camera.add(light);  // a headlight: what faces the viewer is lit
  this.controls = new THREE.OrbitControls(this.camera, canvas);
  this.controls.enableKeys = false;
  this.regionMeshes = [];  // {label, mesh, wire, source, triangleIds}
  this.wireframe = false;
  var self = this;
  this.controls.addEventListener('change', function () { self.draw(); });
};

// Adds the boundary of a mesh or a surface: triangles with `region` behind and `other` in front.
// source: {kind, index, points, tets?, boundaryTet?}
MV.View3d.prototype.addBoundary = function (points, triangles, region, other, source) {
  var position = new THREE.BufferAttribute(points, 3);
  var nt = triangles.length / 3, byLabel = {};
  // two passes (count, then fill typed arrays): the frog's million triangles without growing arrays
  function slot(label) {
    if (!byLabel[label]) byLabel[label] = { count: 0, at: 0 };
    return byLabel[label];
  }
  for (var t = 0; t < nt; t++) {
    slot(region[t]).count++;
    if (other && other[t] >= 0) slot(other[t]).count++;
  }
  Object.keys(byLabel).forEach(function (l) {
    byLabel[l].indices = new Uint32Array(3 * byLabel[l].count);
    byLabel[l].ids = new Uint32Array(byLabel[l].count);
  });
  for (var u = 0; u < nt; u++) {
    var b = byLabel[region[u]], i = b.at++;
    b.indices[3 * i] = triangles[3 * u]; b.indices[3 * i + 1] = triangles[3 * u + 1]; b.indices[3 * i + 2] = triangles[3 * u + 2];
    b.ids[i] = u;
    if (other && other[u] >= 0) {  // the same triangle, facing the other region
      var c = byLabel[other[u]], j = c.at++;
      c.indices[3 * j] = triangles[3 * u]; c.indices[3 * j + 1] = triangles[3 * u + 2]; c.indices[3 * j + 2] = triangles[3 * u + 1];
      c.ids[j] = u;
    }
  }
  var self = this;
  Object.keys(byLabel).map(Number).sort(function (a, b) { return a - b; }).forEach(function (label) {
    var b = byLabel[label];
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', position);
    geometry.setIndex(new THREE.BufferAttribute(b.indices, 1));
    geometry.computeBoundingSphere();
    var rgb = MV.labelRgb(label);
    // A tet mesh's boundary is oriented outward from each region (interfaces once per side), so
    // its back faces are hidden until a clip opens it: culling them halves what SwiftShader
    // rasterises for the frog. Surfaces from files may be open or inconsistently oriented.
    var material = new THREE.MeshPhongMaterial({
      color: new THREE.Color(rgb[0] / 255, rgb[1] / 255, rgb[2] / 255), flatShading: true,
      specular: 0x000000, shininess: 0, side: source.kind === 'mesh' ? THREE.FrontSide : THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1
    });
    var mesh = new THREE.Mesh(geometry, material);
    var wire = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: 0x202020, wireframe: true }));
    wire.visible = false;
    self.scene.add(mesh);
    self.scene.add(wire);
    self.regionMeshes.push({ label: label, mesh: mesh, wire: wire, source: source, triangleIds: b.ids });
  });
};

MV.View3d.prototype.resize = function () {
  var r = this.canvas.getBoundingClientRect();
  var w = Math.max(1, Math.round(r.width)), h = Math.max(1, Math.round(r.height));
  this.renderer.setPixelRatio(window.devicePixelRatio || 1);
  this.renderer.setSize(w, h, false);
  this.camera.aspect = w / h;
  this.camera.updateProjectionMatrix();
};

// The camera looking at the scene's bounding box from `direction` (world), up = `up`.
MV.View3d.prototype.frame = function (bounds, direction, up) {
  var c = new THREE.Vector3((bounds[0] + bounds[3]) / 2, (bounds[1] + bounds[4]) / 2, (bounds[2] + bounds[5]) / 2);
  var radius = 0.5 * Math.hypot(bounds[3] - bounds[0], bounds[4] - bounds[1], bounds[5] - bounds[2]) || 1;
  var distance = radius / Math.sin(this.camera.fov * Math.PI / 360) * 1.05;
  var d = new THREE.Vector3(direction[0], direction[1], direction[2]).normalize();
  this.camera.up.set(up[0], up[1], up[2]);
  this.camera.position.copy(c).addScaledVector(d, distance);
  this.camera.near = distance / 100;
  this.camera.far = distance * 10;
  this.camera.updateProjectionMatrix();
  this.controls.target.copy(c);
  this.controls.update();
  this.radius = radius;
  this.centre = c;
};

MV.View3d.prototype.applyVisibility = function () {
  var wire = this.wireframe;
  this.regionMeshes.forEach(function (r) {
    r.mesh.visible = MV.labelVisible(r.label);
    r.wire.visible = r.mesh.visible && wire;
  });
};

MV.View3d.prototype.setClipping = function (planes, translucent) {
  this.regionMeshes.forEach(function (r) {
    r.mesh.material.clippingPlanes = planes;
    if (r.source.kind === 'mesh') r.mesh.material.side = planes.length || translucent ? THREE.DoubleSide : THREE.FrontSide;
    r.wire.material.clippingPlanes = planes;
    r.mesh.material.transparent = translucent;
    r.mesh.material.opacity = translucent ? 0.15 : 1;
    r.mesh.material.depthWrite = !translucent;
    r.mesh.material.needsUpdate = true;
    r.wire.material.needsUpdate = true;
  });
};

MV.View3d.prototype.draw = function () {
  this.renderer.render(this.scene, this.camera);
  if (this.onDraw) this.onDraw();
};
