# The fuzz targets of tests/fuzz, built with clang (ASan + UBSan) in a build of their own under the
# test build (only the parsers are compiled), each run for a few seconds from its seeds and kept
# crash inputs: a crash, leak or sanitizer report fails the test. Skipped without clang's fuzzer
# runtime. MEDMESH_FUZZ_SECONDS (default 5) sets the time per target.
. "$(dirname "$0")/../lib.sh"
require_program clang++
ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1 ||
  skip "clang's libFuzzer runtime is not installed (libclang-rt-14-dev)"
build="$MEDMESH_BIN/../fuzz"
start=$(date +%s)
# vdb has open findings (tests/fuzz/README.md: OpenVDB leaks and allocates what a file states), and
# dicom's campaigns are still short (GDCM, too, trusts what a file states). Their corpora are
# replayed, not mutated, so that CI fails on regressions and not on what a long campaign must find.
replayed="vdb dicom"
targets=$(ls "$MEDMESH_SOURCE_DIR"/tests/fuzz/fuzz_*.cpp | sed 's|.*/fuzz_||; s|\.cpp$||' | grep -v '^support$' | grep -v '^vdb$' | grep -v '^dicom$')
"$MEDMESH_SOURCE_DIR/scripts/fuzz" $targets --build "$build" --seconds "${MEDMESH_FUZZ_SECONDS:-5}" | tee "$WORK/fuzz.txt" ||
  fail "a fuzz target failed: $(grep FAILED "$WORK/fuzz.txt")"
[ "$(grep -c ': [0-9]* executions' "$WORK/fuzz.txt")" -ge 8 ] || fail "fewer than 8 fuzz targets ran"
for target in $replayed; do
  corpus=()
  for folder in seeds regressions; do
    [ -d "$MEDMESH_SOURCE_DIR/tests/fuzz/$folder/$target" ] && corpus+=("$MEDMESH_SOURCE_DIR/tests/fuzz/$folder/$target")
  done
  "$build/bin/fuzz_$target" -runs=0 -timeout=10 "${corpus[@]}" >"$WORK/$target.log" 2>&1 ||
    fail "fuzz_$target failed on its corpus: $(grep -m1 ERROR "$WORK/$target.log")"
  echo "$target: corpus replayed ($(ls "${corpus[@]}" | wc -l) files)"
done
echo "fuzz smoke run (build and runs): $(($(date +%s) - start)) s"
