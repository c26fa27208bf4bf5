# Bad input: the contract's exit code, one error line naming the file (and line), no output left.
. "$(dirname "$0")/../lib.sh"
# Two tets of labels 1 and 2 sharing a face.
cat >m.node <<'N'
5 3 0 0
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 1
N
cat >m.ele <<'E'
2 4 1
1 1 2 3 4 1
2 2 5 3 4 2
E
tet2fem m -o ok.inp --material 1=10,0.3 --material 2=20,0.3 -q || fail "a valid deck was refused"
expect_failure 2 '^tet2fem: error: region 2 .*has no material' tet2fem m -o a.inp --material 1=10,0.3
expect_failure 1 "^tet2fem: error: young's modulus of label 1 must be > 0" tet2fem m -o a.inp --material 1=0,0.3 --material 2=1,0.3
expect_failure 1 "^tet2fem: error: young's modulus of label 1 must be > 0" tet2fem m -o a.inp --material 1=-5,0.3 --material 2=1,0.3
expect_failure 1 "^tet2fem: error: poisson's ratio of label 2 must be in \(-1, 0.5\)" tet2fem m -o a.inp --material 1=1,0.3 --material 2=1,0.5
expect_failure 1 "^tet2fem: error: poisson's ratio of label 2 must be in \(-1, 0.5\)" tet2fem m -o a.inp --material 1=1,0.3 --material 2=1,-1
expect_failure 1 '^tet2fem: error: --material 1=abc,0.3: .abc. is not a number' tet2fem m -o a.inp --material 1=abc,0.3
expect_failure 1 '^tet2fem: error: --material 3: expected L=E,NU' tet2fem m -o a.inp --material 3
expect_failure 1 '^tet2fem: error: unknown deck format .\.stl. \(formats: .*\.inp .*\.bdf .*\.msh.*\) \(a\.stl\)' tet2fem m -o a.stl
expect_failure 1 '^tet2fem: error: unknown deck format' tet2fem m -o noextension
expect_failure 2 '^tet2fem: error: .*missing' tet2fem missing -o a.inp
printf 'label,name,E,nu,density\n1,liver,10,0.3,1e-9\n2,bone,abc,0.3,\n' >bad.csv
expect_failure 2 "^tet2fem: error: bad young's modulus 'abc' \(bad\.csv, line 3\)" tet2fem m -o a.inp --materials bad.csv
printf '1,liver,10,0.3\n2,bone,1000,0.7\n' >nu.csv
expect_failure 2 "^tet2fem: error: poisson's ratio of label 2 .*\(nu\.csv, line 2\)" tet2fem m -o a.inp --materials nu.csv
printf '1,liver\n1,spleen\n' >names.csv
expect_failure 2 '^tet2fem: error: label 1 named twice \(names\.csv, line 2\)' tet2fem m -o a.inp --names names.csv
printf '1,liver,extra\n' >names3.csv
expect_failure 2 "^tet2fem: error: expected 'label,name', got 3 fields \(names3\.csv, line 1\)" tet2fem m -o a.inp --names names3.csv
expect_failure 4 '^tet2fem: error: .*nowhere/a\.inp' tet2fem m -o nowhere/a.inp --material 1=10,0.3 --material 2=20,0.3
no_files_except m.node m.ele ok.inp bad.csv nu.csv names.csv names3.csv
