# The fuzz targets of tests/fuzz, built with clang (ASan + UBSan) in a build of their own under the
# test build (only the parsers are compiled), each mutating its seeds and kept crash inputs for a
# few seconds: a crash, leak, sanitizer report or slow input fails the test. Every target runs,
# from a fixed libFuzzer seed, so that a run is repeatable (up to where the time cuts it).
# Skipped without clang's fuzzer runtime. MEDMESH_FUZZ_SECONDS (default 10) sets the time per
# target: about 2 minutes for the ten.
. "$(dirname "$0")/../lib.sh"
require_program clang++
ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1 ||
  skip "clang's libFuzzer runtime is not installed (libclang-rt-14-dev)"
build="$MEDMESH_BIN/../fuzz"
start=$(date +%s)
targets=$(ls "$MEDMESH_SOURCE_DIR"/tests/fuzz/fuzz_*.cpp | sed 's|.*/fuzz_||; s|\.cpp$||' | grep -v '^support$')
# The timeout is the wall's: CI shares its cores with the other tests, so a slow input must be
# slow by far (a campaign's own limit is 10 s).
"$MEDMESH_SOURCE_DIR/scripts/fuzz" $targets --build "$build" --seconds "${MEDMESH_FUZZ_SECONDS:-10}" --seed 1 \
  --timeout 30 | tee "$WORK/fuzz.txt" || fail "a fuzz target failed: $(grep FAILED "$WORK/fuzz.txt")"
for target in $targets; do
  runs=$(sed -n "s/^$target: \([0-9]*\) executions.*/\1/p" "$WORK/fuzz.txt")
  # More executions than seeds and kept inputs: the target mutated, not only replayed its corpus.
  corpus=0
  for folder in seeds regressions; do
    if [ -d "$MEDMESH_SOURCE_DIR/tests/fuzz/$folder/$target" ]; then
      corpus=$((corpus + $(find "$MEDMESH_SOURCE_DIR/tests/fuzz/$folder/$target" -type f | wc -l)))
    fi
  done
  [ -n "$runs" ] && [ "$runs" -gt "$corpus" ] || fail "fuzz_$target ran ${runs:-no} inputs, not more than its $corpus seeds"
done
echo "fuzz smoke run (build and runs): $(($(date +%s) - start)) s"
