# --help lists every option with its default; --version names the tool and medmesh's version.
. "$(dirname "$0")/../lib.sh"
surfsmooth --help >help.txt || fail "--help exited non-zero"
for option in --method laplace taubin hc sinc --iterations --lambda --mu --pass-band --window nuttall --alpha --beta --convergence \
              --feature-angle --edge-angle --feature-edge-smoothing --boundary-smoothing --max-displacement \
              --ascii --json --progress --threads -q -v --version; do
  grep -q -- "$option" help.txt || fail "--help does not mention $option"
done
for default in '--iterations INT:>=1=10' '=0.01' '--feature-angle FLOAT:in \[0, 180\]=60' '--edge-angle FLOAT:in \[0, 180\]=15'; do
  grep -q -- "$default" help.txt || fail "--help does not show the default '$default'"
done
grep -q "Examples:" help.txt || fail "--help has no examples"
surfsmooth --version >version.txt
grep -Eq '^surfsmooth medmesh [0-9]+\.[0-9]+\.[0-9]+$' version.txt || fail "bad --version: $(cat version.txt)"
