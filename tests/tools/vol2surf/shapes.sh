# A sphere (r 12 mm) and a torus (R 12, r 5) voxelised at 1 mm as label maps: closed, edge-manifold,
# genus 0 and 1, outward (positive volume) within 2 % of the analytic volume; the report's fields;
# a binary PLY with provenance; the same bytes for any --threads and on every run; stdin and stdout.
. "$(dirname "$0")/../lib.sh"
VOLUMES="$(dirname "$0")/volumes.py"
for shape in sphere torus; do
  volume=$("$PY" "$VOLUMES" $shape $shape.mha)
  dcm2vol $shape.mha --labels -o $shape.vdb -q
  vol2surf $shape.vdb -o $shape.ply --json >$shape.json  # the only label is the default
  genus=0; [ $shape = torus ] && genus=1
  [ "$(json $shape.json "j['closed'] and j['boundary_edges'] == 0 and j['non_manifold_edges'] == 0")" = True ] ||
    fail "$shape: not closed and manifold: $(cat $shape.json)"
  [ "$(json $shape.json "(j['shells'], j['genus'], j['euler_characteristic'])")" = "(1, $genus, $((2 - 2 * genus)))" ] ||
    fail "$shape: shells/genus/euler $(json $shape.json "(j['shells'], j['genus'], j['euler_characteristic'])")"
  near "$(json $shape.json "j['enclosed_volume'] / $volume")" 1 0.02 ||
    fail "$shape: volume $(json $shape.json "j['enclosed_volume']") mm^3, analytic $volume"
  echo "$shape: $(json $shape.json "j['triangles']") triangles, volume $(json $shape.json "round(j['enclosed_volume'], 1)") mm^3 (analytic $volume)"
done
for key in input output method iso label pad triangles vertices euler_characteristic genus shells closed boundary_edges \
           non_manifold_edges enclosed_volume merged_vertices kept_degenerate_triangles threads seconds seconds_mesh; do
  [ "$(json torus.json "'$key' in j")" = True ] || fail "--json lacks $key"
done
[ "$(json torus.json "(j['method'], j['iso'], j['label'])")" = "('mc', 0.5, 2)" ] || fail "method/iso/label"

# Binary little-endian PLY with the command line as provenance.
head -c 400 torus.ply | grep -aq '^format binary_little_endian 1.0' || fail "not binary little-endian PLY"
head -c 400 torus.ply | grep -aq '^comment medmesh .*vol2surf torus.vdb' || fail "no provenance comment"
# Deterministic: threads and repeated runs give the same bytes (but for the provenance comment, which
# holds the command line).
body() { grep -av '^comment ' "$1"; }
vol2surf torus.vdb --label 2 -o reference.ply --threads 1 -q
for threads in 1 2 3; do
  vol2surf torus.vdb --label 2 -o t$threads.ply --threads $threads -q
  cmp -s <(body reference.ply) <(body t$threads.ply) || fail "--threads $threads wrote different bytes"
done
cp reference.ply first.ply
vol2surf torus.vdb --label 2 -o reference.ply --threads 1 -q
cmp -s reference.ply first.ply || fail "two runs of the same command wrote different bytes"
# stdin and stdout
vol2surf - --label 2 -o - -q <torus.vdb >stdout.ply
cmp -s <(body reference.ply) <(body stdout.ply) || fail "stdin/stdout gave another surface"
# Text report
vol2surf torus.vdb -o text.ply >report.txt
for text in "method: mc, iso 0.5 of label 2" "shells: 1, euler characteristic: 0, genus: 1, closed" "enclosed volume:"; do
  grep -qF "$text" report.txt || fail "text report lacks '$text': $(cat report.txt)"
done
# ASCII PLY: the same surface as text.
vol2surf torus.vdb -o ascii.ply --ascii -q
grep -aq '^format ascii 1.0' ascii.ply || fail "--ascii"
grep -aq "^element face $(json torus.json "j['triangles']")\$" ascii.ply || fail "--ascii face count"
