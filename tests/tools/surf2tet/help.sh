# --help lists every option with its default; --version names the tool and medmesh.
. "$(dirname "$0")/../lib.sh"

surf2tet --help >help.txt || fail "--help exited non-zero"
for option in --switches --radius-edge --min-dihedral --max-volume --optimize --regions --fill-cavities --repair \
              --no-check --no-vtk --ascii -o --json -q -v --threads; do
  grep -q -- "$option" help.txt || fail "--help does not list $option"
done
grep -q -- '--radius-edge.*1.414' help.txt || fail "--help does not give the radius-edge default"
surf2tet --version | grep -Eq '^surf2tet medmesh [0-9]+\.[0-9]+\.[0-9]+' || fail "--version: $(surf2tet --version)"
