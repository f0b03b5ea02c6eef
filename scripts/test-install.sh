#!/usr/bin/env bash
# The install and the CMake package, as a user of the library meets them: installs the existing
# Release build (./build, or TVIV_BUILD_DIR; nothing is configured or built in it) to a
# temporary prefix, builds examples/consumer against that prefix alone (with every installed
# header compiled, TVIV_CONSUMER_CHECK_HEADERS), runs the consumer and the installed tviv on the
# same synthetic series and compares: 4-simplices (`tviv extract --json`), tetrahedra after
# projection (`tviv project --json`), the checks run and the verdict (extract's exit status);
# the consumer again on the series written as a .pvd (`tviv synth`) must print the same.
# Also checks that every header under */include is installed and that bad input exits 2 with
# one line. Removes the temporary folder. Exit 0 when all agree, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TVIV_BUILD_DIR:-build}
if [ ! -f "$build/CMakeCache.txt" ] || [ ! -x "$build/apps/tviv" ]; then
  echo "test-install: no built tree in $build (run scripts/build.sh first)" >&2
  exit 2
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/tviv-test-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "test-install: FAIL: $*" >&2; exit 1; }
step() {  # step LOG COMMAND...: runs it, shows the log's tail if it fails
  local log=$1; shift
  "$@" >"$log" 2>&1 || { tail -n 30 "$log" >&2; fail "$* (log above)"; }
}

step "$work/install.log" cmake --install "$build" --prefix "$prefix"
libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:[A-Z]*=//p' "$build/CMakeCache.txt")
libdir=${libdir:-lib}

# Every public header of the source tree is installed (a header nothing includes yet would go
# unnoticed by the compile check below).
for library in core geometry validate render; do (cd $library/include && find tviv -name '*.hpp'); done |
  sort >"$work/headers-source"
(cd "$prefix/include" && find tviv -name '*.hpp' | sort) >"$work/headers-installed"
if ! diff "$work/headers-source" "$work/headers-installed" >"$work/headers.diff"; then
  sed 's/^/  /' "$work/headers.diff" >&2
  fail "installed headers differ from core|geometry|validate|render/include (< missing, > extra)"
fi

# The consumer sees the temporary prefix only (no package registry), with the main build's
# compilers (the libraries are static: the same compiler and standard library).
compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
step "$work/consumer-configure.log" cmake -S examples/consumer -B "$work/consumer" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$compiler" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  -DTVIV_CONSUMER_CHECK_HEADERS=ON
found=$(sed -n 's/^tviv_DIR:[A-Z]*=//p' "$work/consumer/CMakeCache.txt")
[ "$found" = "$prefix/$libdir/cmake/tviv" ] || fail "the consumer found tviv in '$found', not in $prefix"
step "$work/consumer-build.log" cmake --build "$work/consumer" -j "$(nproc 2>/dev/null || echo 2)"

# The same synthetic series through the consumer and through the installed program.
series=(blobs 20 40); dims=10; steps=3
tviv=("$prefix/bin/tviv")
data=(--data "${series[0]}" --synth-dims "$dims" "$dims" "$dims" --synth-steps "$steps"
      --alpha "${series[1]}" --beta "${series[2]}" --quiet)
consumer_status=0
"$work/consumer/tviv_consumer" "synthetic:${series[0]}" "${series[@]:1}" --dims "$dims" \
  --steps "$steps" >"$work/consumer.out" || consumer_status=$?
extract_status=0
"${tviv[@]}" extract "${data[@]}" -o "$work/volume.tv4" --json >"$work/extract.json" ||
  extract_status=$?
"${tviv[@]}" project "${data[@]}" -o "$work/projected.vtu" --json --no-validate \
  >"$work/project.json" || fail "the installed tviv project: exit $?"

value() { sed -n "s/^$1 //p" "$work/consumer.out"; }
json_number() { grep -oE "\"$1\": [0-9]+" "$2" | grep -oE '[0-9]+$'; }
simplices=$(json_number simplices "$work/extract.json")
tets=$(json_number tets_out "$work/project.json")
[ -n "$simplices" ] && [ -n "$tets" ] || fail "no counts in tviv's JSON ($work/*.json)"
[ "$(value simplices)" = "$simplices" ] ||
  fail "consumer: $(value simplices) 4-simplices, tviv extract: $simplices"
[ "$(value tetrahedra)" = "$tets" ] || fail "consumer: $(value tetrahedra) tetrahedra, tviv project: $tets"
checks_consumer=$(sed -n 's/^check \([^ ]*\) .*/\1/p' "$work/consumer.out" | paste -sd' ')
checks_tviv=$(grep -oE '"name": "[^"]+"' "$work/extract.json" | sed 's/.*: "//; s/"$//' | paste -sd' ')
[ "$checks_consumer" = "$checks_tviv" ] ||
  fail "consumer ran checks '$checks_consumer', tviv extract '$checks_tviv'"
[ "$consumer_status" = "$extract_status" ] ||
  fail "consumer exit $consumer_status ($(value verdict)), tviv extract exit $extract_status"
[ "$(value verdict)" = PASS ] && [ "$consumer_status" = 0 ] ||
  fail "the checks fail on ${series[0]} [${series[1]}, ${series[2]}]: $(cat "$work/consumer.out")"

# The same series written as a .pvd by the installed tviv and read back by the consumer (the file
# readers, with their private pugixml and zlib, linked from the package): the same output.
mkdir "$work/series"
step "$work/synth.log" "${tviv[@]}" synth "${series[0]}" --dims "$dims" "$dims" "$dims" \
  --steps "$steps" -o "$work/series/${series[0]}.pvd" --quiet
"$work/consumer/tviv_consumer" "$work/series/${series[0]}.pvd" "${series[1]}" "${series[2]}" \
  >"$work/consumer-file.out" || fail "the consumer on the .pvd: exit $? ($(cat "$work/consumer-file.out"))"
diff "$work/consumer.out" "$work/consumer-file.out" >&2 ||
  fail "the consumer's output on the synthetic name and on its .pvd differ (diff above)"

# Components: a project asking for tviv::core alone configures and builds with CGAL, Eigen, glm,
# libpng and pkg-config (OSMesa) hidden from find_package, reads the .pvd above and sees no other
# stage; asked for geometry with CGAL hidden it must fail, and so must an unknown component.
mkdir "$work/core-only"
cat >"$work/core-only/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(tviv_core_only LANGUAGES CXX)
set(TVIV_COMPONENTS core CACHE STRING "components to ask for")
find_package(tviv 0.1 REQUIRED COMPONENTS ${TVIV_COMPONENTS})
foreach(stage geometry render validate)
  if(TARGET tviv::${stage} AND NOT stage IN_LIST TVIV_COMPONENTS)
    message(FATAL_ERROR "tviv::${stage} was loaded though only ${TVIV_COMPONENTS} was asked for")
  endif()
endforeach()
add_executable(core_only main.cpp)
target_link_libraries(core_only PRIVATE tviv::core)
CMAKE
cat >"$work/core-only/main.cpp" <<'CPP'
#include <iostream>
#include "tviv/core/io.hpp"
int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const tviv::TimeSeries series = tviv::open_series({argv[1]});
  std::cout << series.step_count() << " steps\n";
}
CPP
hidden=(-DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON
        -DCMAKE_DISABLE_FIND_PACKAGE_glm=ON -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON
        -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)
core_only=(-S "$work/core-only" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$compiler"
           -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "${hidden[@]}")
step "$work/core-only-configure.log" cmake "${core_only[@]}" -B "$work/core-only/build"
step "$work/core-only-build.log" cmake --build "$work/core-only/build"
[ "$("$work/core-only/build/core_only" "$work/series/${series[0]}.pvd")" = "$steps steps" ] ||
  fail "the core-only consumer did not read $steps steps from the .pvd"
if cmake "${core_only[@]}" -B "$work/core-only/geometry" -DTVIV_COMPONENTS=geometry \
     >"$work/core-only-geometry.log" 2>&1; then
  fail "COMPONENTS geometry configured with CGAL hidden (its dependencies were not looked for)"
fi
unknown_status=0
cmake "${core_only[@]}" -B "$work/core-only/unknown" -DTVIV_COMPONENTS=shading \
  >"$work/core-only-unknown.log" 2>&1 || unknown_status=$?
[ "$unknown_status" != 0 ] && grep -q "no component 'shading'" "$work/core-only-unknown.log" ||
  fail "an unknown component was not refused by name (exit $unknown_status, $work/core-only-unknown.log)"

# Bad input: exit 2, one line on standard error, nothing on standard output.
bad_status=0
"$work/consumer/tviv_consumer" "$work/missing.pvd" 0 1 >"$work/bad.out" 2>"$work/bad.err" ||
  bad_status=$?
[ "$bad_status" = 2 ] && [ ! -s "$work/bad.out" ] && [ "$(wc -l <"$work/bad.err")" = 1 ] &&
  grep -q missing.pvd "$work/bad.err" ||
  fail "bad input: exit $bad_status, stdout '$(cat "$work/bad.out")', stderr '$(cat "$work/bad.err")'"

libraries=$(find "$prefix/$libdir" -name 'libtviv_*' | wc -l)
echo "test-install: installed $(wc -l <"$work/headers-installed") headers, $libraries libraries and tviv;" \
     "the consumer built against them agrees with tviv on ${series[0]} ${dims}^3 x $steps steps" \
     "[${series[1]}, ${series[2]}] (and on it as a .pvd): $simplices 4-simplices, $tets tetrahedra," \
     "checks $checks_consumer: PASS; COMPONENTS core alone needs no CGAL, glm, PNG or OSMesa"
