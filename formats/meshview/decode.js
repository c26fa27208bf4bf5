// The page's data: a JSON description (#meshview-description) and base64 typed arrays
// (#meshview-array-N), decoded on first use so that the page is drawn before arrays it does not
// need yet (interior tets, measures) are touched.
'use strict';
var MV = {};
// Seconds since navigation start at each stage of opening, for the summary (and the benchmark).
MV.timings = {};
MV.mark = function (name) { MV.timings[name] = performance.now() / 1000; };
MV.mark('script');

MV.description = JSON.parse(document.getElementById('meshview-description').textContent);

MV.arrayTypes = {
  u8: Uint8Array, u16: Uint16Array, u32: Uint32Array, i16: Int16Array, i32: Int32Array, f32: Float32Array
};

// Varint-coded arrays of compact pages (libcore/view/view_scene.h): LEB128 numbers, each either
// (largest index so far + 1 - index) for "first-use", or the zigzag-coded difference from the
// value before for "delta".
MV.decodeVarints = function (bytes, count, encoding, Type, id) {
  var out = new Type(count), at = 0, n = bytes.length, top = -1, previous = 0, firstUse = encoding === 'first-use';
  if (!firstUse && encoding !== 'delta') throw new Error('array ' + id + ': unknown encoding ' + encoding);
  for (var i = 0; i < count; i++) {
    var v = 0, scale = 1, b;
    do {
      if (at >= n) throw new Error('array ' + id + ' ends after ' + i + ' of ' + count + ' values');
      b = bytes[at++];
      v += (b & 127) * scale;
      scale *= 128;
    } while (b & 128);
    var x = firstUse ? top + 1 - v : previous + (v % 2 ? -(v + 1) / 2 : v / 2);
    if (x < 0) throw new Error('array ' + id + ': value ' + i + ' is negative');
    out[i] = x;
    if (x > top) top = x;
    previous = x;
  }
  if (at !== n) throw new Error('array ' + id + ' has ' + (n - at) + ' bytes after its ' + count + ' values');
  return out;
};

MV.decodeBase64 = function (text) {
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text);  // native, several times faster
  var binary = atob(text);
  var n = binary.length, bytes = new Uint8Array(n);
  for (var i = 0; i < n; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
};

MV.arrayCache = {};

// The arrays' elements, found when first asked for (a mesh's interior comes after the scripts and
// exists only once the browser has read that far); they leave the document when the page is ready
// (MV.detachArrays), so that the document itself stays small.
MV.arrayElements = {};
MV.arrayEntry = function (id) {
  if (!MV.arrayElements[id]) {
    var e = document.getElementById('meshview-array-' + id);
    if (!e) throw new Error('array ' + id + ' is missing from the page');
    MV.arrayElements[id] = {
      type: e.dataset.type, count: Number(e.dataset.count), encoding: e.dataset.encoding || '', element: e
    };
  }
  return MV.arrayElements[id];
};

// The elements leave the document but stay referenced here: their text is not copied (for the
// frog, copying 100 MB of text took longer than drawing), and is read when first needed.
MV.detachArrays = function () {
  Array.prototype.forEach.call(document.querySelectorAll('script[id^="meshview-array-"]'), function (e) {
    MV.arrayEntry(e.id.substr(15)).element.remove();
  });
};

// Array `id` as its typed array (cached).
MV.array = function (id) {
  if (MV.arrayCache[id]) return MV.arrayCache[id];
  var a = MV.arrayEntry(id);
  var Type = MV.arrayTypes[a.type];
  var bytes = MV.decodeBase64(a.element.textContent), array;
  if (a.encoding) {
    array = MV.decodeVarints(bytes, a.count, a.encoding, Type, id);
  } else {
    if (bytes.length !== a.count * Type.BYTES_PER_ELEMENT)
      throw new Error('array ' + id + ' has ' + bytes.length + ' bytes for ' + a.count + ' values');
    array = new Type(bytes.buffer, 0, a.count);
  }
  a.element.textContent = '';  // decoded: its text is no longer needed
  MV.arrayCache[id] = array;
  return array;
};

// Element count of array `id` without decoding it.
MV.arrayCount = function (id) { return MV.arrayEntry(id).count; };

// Run-length coded values (values[r] repeated lengths[r] times) into one typed array.
MV.decodeRuns = function (values, lengths, total) {
  var out = new (values.constructor)(total);
  var at = 0;
  for (var r = 0; r < values.length; r++) {
    var end = at + lengths[r];
    if (end > total) throw new Error('run-length data longer than the volume');
    out.fill(values[r], at, end);
    at = end;
  }
  if (at !== total) throw new Error('run-length data shorter than the volume');
  return out;
};

// A measure or field as floats: fixed-point arrays are scaled back (value = offset + q * scale).
MV.measureValues = function (entry) {
  if (entry.values) return entry.values;
  if (entry.computed) {  // a compact page's measures (measures.js)
    MV.computeMeasures(MV.description.meshes.filter(function (m) { return m.measures.indexOf(entry) >= 0; })[0]);
    return entry.values;
  }
  var raw = MV.array(entry.array);
  var values;
  if (entry.scale !== undefined) {
    values = new Float32Array(raw.length);
    for (var i = 0; i < raw.length; i++) values[i] = entry.offset + raw[i] * entry.scale;
  } else {
    values = raw;
  }
  entry.values = values;
  return values;
};
