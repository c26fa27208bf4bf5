// Colours: regions' colours come from the description (the same in 2-D and 3-D, and in every page);
// measures use viridis, which stays readable in grey and for colour-blind readers.
MV.regionByLabel = {};
MV.description.regions.forEach(function (r) {
  r.rgb = [parseInt(r.colour.substr(1, 2), 16), parseInt(r.colour.substr(3, 2), 16), parseInt(r.colour.substr(5, 2), 16)];
  r.visible = true;
  MV.regionByLabel[r.label] = r;
});

MV.labelRgb = function (label) {
  var r = MV.regionByLabel[label];
  return r ? r.rgb : [200, 200, 200];
};

MV.labelVisible = function (label) {
  var r = MV.regionByLabel[label];
  return r ? r.visible : true;
};

MV.regionName = function (label) {
  var r = MV.regionByLabel[label];
  return r ? r.name : 'label ' + label;
};

// Viridis at 9 stops (matplotlib's table), linearly interpolated.
MV.viridisStops = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141], [39, 173, 129],
  [92, 200, 99], [170, 220, 50], [253, 231, 37]];

// Colour of t in [0, 1] as [r, g, b] in [0, 1].
MV.colourMap = function (t, out) {
  if (!(t >= 0)) t = 0;
  if (t > 1) t = 1;
  var x = t * 8, i = Math.min(7, Math.floor(x)), f = x - i;
  var a = MV.viridisStops[i], b = MV.viridisStops[i + 1];
  out[0] = (a[0] + (b[0] - a[0]) * f) / 255;
  out[1] = (a[1] + (b[1] - a[1]) * f) / 255;
  out[2] = (a[2] + (b[2] - a[2]) * f) / 255;
  return out;
};

MV.formatNumber = function (v) {
  if (v === 0) return '0';
  var a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(3);
  return Number(v.toPrecision(4)).toString();
};

MV.showColourBar = function (name, lo, hi) {
  var bar = document.getElementById('colourbar');
  if (name === null) {
    bar.hidden = true;
    MV.colourBar = null;
    return;
  }
  bar.hidden = false;
  MV.colourBar = { name: name, min: lo, max: hi };
  var canvas = document.getElementById('colourbar-ramp');
  var ctx = canvas.getContext('2d');
  var c = [0, 0, 0];
  for (var x = 0; x < canvas.width; x++) {
    MV.colourMap(x / (canvas.width - 1), c);
    ctx.fillStyle = 'rgb(' + Math.round(c[0] * 255) + ',' + Math.round(c[1] * 255) + ',' + Math.round(c[2] * 255) + ')';
    ctx.fillRect(x, 0, 1, canvas.height);
  }
  document.getElementById('colourbar-min').textContent = MV.formatNumber(lo);
  document.getElementById('colourbar-max').textContent = MV.formatNumber(hi);
  document.getElementById('colourbar-name').textContent = name;
};
