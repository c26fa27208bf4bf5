# Steps run in the order given on the command line, and may repeat: --label then --gaussian blurs a
# mask, the reverse refuses to blur labels; a threshold before or after a blur selects different
# voxels; the JSON report lists the steps in that order.
. "$(dirname "$0")/../lib.sh"
"$PY" "$(dirname "$0")/make_volume.py"
dcm2vol labels.mha --labels -o labels.vdb -q

volseg labels.vdb --label 1,2 --gaussian 1,2 -o a.vdb --json >a.json
[ "$(json a.json "[s['step'] for s in j['steps']]")" = "['label', 'gaussian']" ] || fail "steps: $(json a.json "j['steps']")"
[ "$(json a.json "j['steps'][0]['selected']")" = 243 ] || fail "label 1,2 should select 216 + 27 voxels"
[ "$(json a.json "j['steps'][1]['voxels_out'] > 243")" = True ] || fail "the blur did not spread"
[ "$(json a.json "j['kind']")" = image ] || fail "kind"
expect_failure 1 '^volseg: error: --gaussian needs an image, this is a labels volume' \
  volseg labels.vdb --gaussian 1,2 --label 1,2 -o b.vdb

# the same steps in two orders: threshold after the blur cuts the corners off
volseg labels.vdb --label 1,2 --threshold 127.5: --gaussian 1,2 -o c.vdb --json >c.json
volseg labels.vdb --label 1,2 --gaussian 1,2 --threshold 127.5: -o d.vdb --json >d.json
[ "$(json c.json "j['steps'][1]['selected']")" = 243 ] || fail "threshold of the mask"
[ "$(json d.json "j['steps'][2]['selected'] < 243")" = True ] || fail "threshold of the blur: $(json d.json "j['steps'][2]")"
[ "$(json c.json "j['stored_voxels']")" != "$(json d.json "j['stored_voxels']")" ] || fail "order made no difference"

# repeats: two blurs are two steps, and blurring twice spreads further than once
volseg labels.vdb --label 1 --gaussian 1,2 --gaussian 1,2 -o e.vdb --json >e.json
[ "$(json e.json "len(j['steps'])")" = 3 ] || fail "a repeated step was not run twice"
[ "$(json e.json "j['steps'][2]['voxels_out'] > j['steps'][1]['voxels_out']")" = True ] || fail "second blur"

# settings apply wherever they stand: --connectivity after the step changes the count (label 4 is two
# voxels touching at a corner)
volseg labels.vdb --label 4 --keep-largest -o f.vdb --json >f.json
[ "$(json f.json "j['steps'][1]['components']")" = 2 ] || fail "6-connected components of label 4"
volseg labels.vdb --label 4 --keep-largest -o f.vdb --connectivity 26 --json >f.json
[ "$(json f.json "j['steps'][1]['components']")" = 1 ] || fail "26-connected components of label 4"

# the text report: one line per step, in order
volseg labels.vdb --label 1,2,3 --min-component 2 --keep-largest -o g.vdb >g.txt
grep -q '^1\. --label 1,2,3: 244 voxels selected' g.txt || fail "text report: $(cat g.txt)"
grep -q '^2\. --min-component 2: 3 components, 1 removed (1 voxels)' g.txt || fail "text report: $(cat g.txt)"
grep -q '^3\. --keep-largest: 2 components, 1 removed (27 voxels)' g.txt || fail "text report: $(cat g.txt)"

# deterministic: the same command writes the same bytes; 1 and 2 threads the same voxels
volseg labels.vdb --label 1,2 --gaussian 1,2 -o a.vdb --json >/dev/null
cp a.vdb a_first.vdb
volseg labels.vdb --label 1,2 --gaussian 1,2 -o a.vdb --json >/dev/null
cmp -s a.vdb a_first.vdb || fail "two runs wrote different bytes"
if "$PY" -c "import pyopenvdb" 2>/dev/null; then
  volseg labels.vdb --label 1,2 --islands-2d 3 --close 1 --gaussian 1,2 -o t1.vdb --threads 1 -q
  volseg labels.vdb --label 1,2 --islands-2d 3 --close 1 --gaussian 1,2 -o t2.vdb --threads 2 -q
  "$PY" - <<'PY' || fail "1 and 2 threads gave different voxels"
import numpy, pyopenvdb
a, b = (pyopenvdb.read(f, "image") for f in ("t1.vdb", "t2.vdb"))
x, y = (numpy.zeros((24, 20, 10), dtype=numpy.float32) for _ in range(2))
a.copyToArray(x); b.copyToArray(y)
assert x.max() > 0 and (x == y).all()
PY
fi
