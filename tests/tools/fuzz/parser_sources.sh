# formats/parser_sources.cmake (what the fuzz build compiles: the parsers and the libcore files they
# need) checked against the normal build's objects: every symbol the listed files' objects use that
# another medmesh object defines must come from a listed file, else the fuzz targets would not link
# (as when the volume builder's block store, a new file, was missing). Fails naming the file to add.
. "$(dirname "$0")/../lib.sh"
require_program nm
list="$MEDMESH_SOURCE_DIR/formats/parser_sources.cmake"
build="$MEDMESH_BIN/.."
# object of SOURCE (formats/x.cpp, libcore/dir/x.cpp) in the normal build
object_of() {
  case "$1" in
    formats/*) echo "$build/formats/CMakeFiles/medmesh_formats.dir/${1#formats/}.o" ;;
    libcore/*) echo "$build/libcore/CMakeFiles/medmesh_core.dir/${1#libcore/}.o" ;;
  esac
}
listed=$(sed -n 's/^ *\(\(formats\|libcore\)\/[A-Za-z0-9_/]*\.cpp\)).*$/\1/p; s/^ *\(\(formats\|libcore\)\/[A-Za-z0-9_/]*\.cpp\) *$/\1/p' "$list" | sort -u)
[ "$(echo "$listed" | wc -l)" -ge 10 ] || fail "cannot read the list in $list"
# Strong definitions (text, data, bss, read-only) of every medmesh object, as "symbol source".
: >"$WORK/defined"
for object in $(find "$build/formats/CMakeFiles/medmesh_formats.dir" "$build/libcore/CMakeFiles/medmesh_core.dir" -name '*.cpp.o'); do
  source=${object#"$build/"}
  source=${source/CMakeFiles\/medmesh_formats.dir\//}
  source=${source/CMakeFiles\/medmesh_core.dir\//}
  source=${source%.o}
  nm --defined-only "$object" | awk -v s="$source" '$2 ~ /^[TDBR]$/ { print $3, s }' >>"$WORK/defined"
done
LC_ALL=C sort -u "$WORK/defined" -o "$WORK/defined"
: >"$WORK/used"
for source in $listed; do
  object=$(object_of "$source")
  [ -f "$object" ] || fail "$source is listed in formats/parser_sources.cmake but is not built ($object)"
  nm -u "$object" | awk '{ print $2 }' >>"$WORK/used"
done
LC_ALL=C sort -u "$WORK/used" -o "$WORK/used"
echo "$listed" >"$WORK/listed"
missing=$(LC_ALL=C join "$WORK/used" "$WORK/defined" | awk '{ print $2 }' | sort -u | grep -vxFf "$WORK/listed" || true)
[ -z "$missing" ] || fail "the parsers use code of files formats/parser_sources.cmake does not list (the fuzz targets would not link): $(echo $missing)"
echo "$(echo "$listed" | wc -l) listed files; every medmesh symbol their objects use is defined in one of them"
