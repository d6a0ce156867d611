#!/usr/bin/env bash
# The installed SDK end to end (docs/sdk.md). Installs the build tree BUILD ($1) into a fresh
# prefix under WORK ($2) and then uses only what is installed there: the installed evgrid writes a
# plugin project of each kind (`evgrid new`), each is configured against the prefix
# (find_package(evgrid)), built with warnings as errors, and its own tests run (its plugin in its
# scenario, metrics.json "finished"); what each run shows of its plugin is checked, and that
# `evgrid new` refuses a bad NAME and a non-empty folder.
#   sdk_test.sh BUILD WORK [CMAKE] [CTEST]      (compilers: CXX, CC, as for CMake)
set -u
BUILD=$1
WORK=$2
CMAKE=${3:-cmake}
CTEST=${4:-ctest}
rm -rf "$WORK" && mkdir -p "$WORK"
P="$WORK/prefix"
E="$P/bin/evgrid"
fails=0
passes=0
# check NAME CONDITION: counts and prints the result; returns 1 when it fails (to show a log).
check() {
  if eval "$2"; then echo "ok: $1"; passes=$((passes + 1)); return 0; fi
  echo "FAIL: $1"; fails=$((fails + 1)); return 1
}
# Nothing of the build or source tree may be found through the environment.
unset EVGRID_PLUGIN_PATH EVGRID_DATA_PATH
cd "$WORK"

# --- The installation --------------------------------------------------------------------------
"$CMAKE" --install "$BUILD" --prefix "$P" > install.log 2>&1
check "cmake --install exits 0" "[ $? -eq 0 ]"
for f in bin/evgrid lib/libevgrid.so.0 include/evgrid/sdk.hpp include/evgrid/plugin.h \
         lib/cmake/evgrid/evgridConfig.cmake lib/cmake/evgrid/evgridConfigVersion.cmake \
         lib/cmake/evgrid/EvgridPlugin.cmake lib/cmake/evgrid/evgridTargets.cmake \
         lib/evgrid/plugins/evgrid_device_bess.so share/evgrid/traces/default/office_load.csv \
         share/evgrid/grids/ell/ell.toml share/evgrid/scenarios/ell-day1.toml; do
  check "installed $f" "[ -f '$P/$f' ]"
done
check "the data folders are copies, not links" \
  "[ ! -L '$P/share/evgrid/traces' ] && [ ! -L '$P/share/evgrid/grids' ] && [ ! -L '$P/share/evgrid/scenarios' ]"
check "bin/evgrid has the run path \$ORIGIN/../lib" "readelf -d '$E' | grep -q 'R.*PATH.*\[\$ORIGIN/../lib\]'"
check "bin/evgrid loads the installed libevgrid" "ldd '$E' | grep -q 'libevgrid.so.0 => $P/bin/../lib/libevgrid.so.0'"
bad_rpath=""
bad_export=""
nplugins=0
for so in "$P"/lib/evgrid/plugins/*.so; do
  nplugins=$((nplugins + 1))
  readelf -d "$so" | grep -q 'R.*PATH.*\[\$ORIGIN/\.\./\.\.\]' || bad_rpath="$bad_rpath $(basename "$so")"
  # Only the entry point is exported: no symbol of the evgrid namespaces (evgrid::, evgrid_lcm::).
  if nm -D --defined-only "$so" | grep -q ' _ZN[0-9]*evgrid'; then bad_export="$bad_export $(basename "$so")"; fi
done
check "plugins installed ($nplugins)" "[ $nplugins -ge 10 ]"
check "every installed plugin has the run path \$ORIGIN/../..:$bad_rpath" "[ -z '$bad_rpath' ]"
check "no installed plugin exports evgrid symbols:$bad_export" "[ -z '$bad_export' ]"
check "libevgrid.so exports the io and models functions" \
  "nm -D --defined-only '$P/lib/libevgrid.so.0' | c++filt | grep -q 'evgrid::io::read_sessions_csv' &&
   nm -D --defined-only '$P/lib/libevgrid.so.0' | c++filt | grep -q 'evgrid::models::solar_position'"
check "the package names no library but libevgrid" \
  "! grep -Eq 'evgrid_(io|models|grid|calib|msg|plan|traffic)' '$P'/lib/cmake/evgrid/evgridTargets*.cmake"

# Every installed header compiles on its own: none needs a header that is not installed.
bad_hdr=""
nhdr=0
while IFS= read -r h; do
  nhdr=$((nhdr + 1))
  echo "#include <${h#$P/include/}>" | "${CXX:-c++}" -std=c++20 -fsyntax-only -I "$P/include" -x c++ - 2>> headers.log \
    || bad_hdr="$bad_hdr ${h#$P/include/}"
done < <(find "$P/include" -name '*.hpp' -o -name '*.h' | sort)
check "$nhdr installed headers compile on their own:$bad_hdr" "[ $nhdr -ge 10 ] && [ -z '$bad_hdr' ]"
check "plugin.h is C" "echo '#include <evgrid/plugin.h>' | '${CC:-cc}' -fsyntax-only -x c -I '$P/include' -"

api=$(sed -n 's/^set(EVGRID_PLUGIN_API_VERSION \([0-9][0-9]*\))$/\1/p' "$P/lib/cmake/evgrid/evgridConfig.cmake")
check "the package's EVGRID_PLUGIN_API_VERSION ($api) is the installed evgrid's" \
  "[ -n '$api' ] && '$E' --version | grep -q '(plugin API $api)\$'"
"$E" plugins > plugins.txt 2> plugins.err
check "the installed evgrid lists its own plugins" "grep -Eq '^device/storage +bess ' plugins.txt"
for sc in "$P"/share/evgrid/scenarios/*.toml; do
  "$E" validate "$sc" > /dev/null 2>> validate.err
  check "installed $(basename "$sc") validates (all its data installed)" "[ $? -eq 0 ]"
done

# --- evgrid new refuses ------------------------------------------------------------------------
"$E" new controller Bad-Name -o bad_name > /dev/null 2> new_bad.err
rc=$?
check "new: a bad NAME exits 2" "[ $rc -eq 2 ]"
check "new: a bad NAME says what was expected" "grep -q \"NAME 'Bad-Name' is not a snake_case identifier; expected\" new_bad.err"
check "new: a bad NAME writes nothing" "[ ! -e bad_name ]"
"$E" new gadget my_gadget > /dev/null 2> new_kind.err
check "new: an unknown kind exits 2" "[ $? -eq 2 ] && grep -q 'expected one of controller | forecaster | device | estimator | planner' new_kind.err"
mkdir -p taken && echo keep > taken/notes.txt
"$E" new controller my_controller -o taken > /dev/null 2> new_taken.err
rc=$?
check "new: a non-empty folder exits 2" "[ $rc -eq 2 ]"
check "new: a non-empty folder is named" "grep -q 'taken exists and is not empty' new_taken.err"
check "new: a non-empty folder is left alone" "[ \"\$(ls -A taken)\" = notes.txt ]"

# --- One project of each kind ------------------------------------------------------------------
# Reads a number from metrics.json with CMake's JSON parser: json_number FILE KEY...
cat > json_get.cmake <<'EOF'
file(READ "${F}" j)
string(REPLACE " " ";" keys "${K}")
string(JSON v GET "${j}" ${keys})
message("${v}")
EOF
json_get() { local f=$1; shift; "$CMAKE" -DF="$f" -DK="$*" -P json_get.cmake 2>&1; }

# A parameter each template declares.
declare -A param=([controller]=gain [forecaster]=alpha [device]=p_rated_kw [estimator]=alpha [planner]=soc_target)
for kind in controller forecaster device estimator planner; do
  name="my_$kind"
  dir="$WORK/$name"
  "$E" new "$kind" "$name" -o "$dir" > "new_$kind.txt" 2>&1
  check "$kind: evgrid new exits 0" "[ $? -eq 0 ]"
  check "$kind: the project's files" "[ -f '$dir/CMakeLists.txt' ] && [ -f '$dir/$name.cpp' ] && [ -f '$dir/README.md' ] && [ -f '$dir/test/$name.toml' ]"
  "$CMAKE" -S "$dir" -B "$dir/build" -G Ninja -DCMAKE_PREFIX_PATH="$P" -DCMAKE_CXX_FLAGS=-Werror \
    > "$dir/configure.log" 2>&1
  check "$kind: configures against the prefix" "[ $? -eq 0 ]" || cat "$dir/configure.log"
  "$CMAKE" --build "$dir/build" -j 2 > "$dir/build.log" 2>&1
  check "$kind: builds without warnings" "[ $? -eq 0 ]" || cat "$dir/build.log"
  so="$dir/build/plugins/evgrid_${kind}_${name}.so"
  check "$kind: built $so" "[ -f '$so' ]"
  check "$kind: the plugin exports its entry point only" \
    "[ \"\$(nm -D --defined-only '$so' | grep -c ' evgrid_plugin_entry_v$api\$')\" -eq 1 ] && ! nm -D --defined-only '$so' | grep -q ' _ZN[0-9]*evgrid'"
  (cd "$dir/build" && "$CTEST" --output-on-failure > ../ctest.log 2>&1)
  check "$kind: its ctest passes" "[ $? -eq 0 ]" || cat "$dir/ctest.log"
  check "$kind: its ctest ran the run and the finished check" \
    "grep -q '${name}_run .*Passed' '$dir/ctest.log' && grep -q '${name}_finished .*Passed' '$dir/ctest.log' && grep -q '100% tests passed, 0 tests failed out of 3' '$dir/ctest.log'"
  "$E" plugins --plugin-path "$dir/build/plugins" > "$dir/plugins.txt" 2>&1
  check "$kind: evgrid plugins --plugin-path lists it" "grep -Eq '^${kind}(/[a-z_]+)? +${name} +1\.0\.0 ' '$dir/plugins.txt'"
  "$E" plugins --describe "$name" --plugin-path "$dir/build/plugins" > "$dir/describe.txt" 2>&1
  check "$kind: evgrid plugins --describe prints its parameter ${param[$kind]}" "grep -q '^ *${param[$kind]} .*default' '$dir/describe.txt'"
  # The README's parameter table lists what the plugin declares, with the same defaults.
  sed -n 's/^    \([a-z_][a-z0-9_]*\)  (.*)  default \([^ ]*\).*/\1 \2/p' "$dir/describe.txt" |
    awk '{ printf "%s %g\n", $1, $2 }' | sort > "$dir/params_declared.txt"
  sed -n 's/^| `\([a-z_][a-z0-9_]*\)` | [^|]* | \([^ ]*\) |.*/\1 \2/p' "$dir/README.md" |
    awk '{ printf "%s %g\n", $1, $2 }' | sort > "$dir/params_readme.txt"
  check "$kind: README.md lists its parameters and defaults as declared ($(tr '\n' ' ' < "$dir/params_declared.txt"))" \
    "[ -s '$dir/params_declared.txt' ] && cmp -s '$dir/params_declared.txt' '$dir/params_readme.txt'"
done

# What each run shows of its plugin.
run="$WORK/my_controller/build/test-run"
rmse_c=$(json_get "$run/metrics.json" controller tracking rmse_kw)
rmse_n=$(json_get "$run/metrics.json" no_control tracking rmse_kw)
check "controller: the battery tracks the plan better than no control (RMSE $rmse_c < $rmse_n kW)" \
  "awk -v c='$rmse_c' -v n='$rmse_n' 'BEGIN { exit !(c + 0 > 0 && c * 2 < n + 0) }'"
check "controller: the battery moved" "[ \"\$(json_get '$run/metrics.json' controller bess throughput_kwh | awk '{ print (\$1 > 1) }')\" = 1 ]"

run="$WORK/my_device/build/test-run"
check "device: timeseries.csv has its channel my_device.temp_c" "head -1 '$run/timeseries.csv' | grep -q ',my_device.temp_c'"
col=$(head -1 "$run/timeseries.csv" | tr ',' '\n' | grep -nx 'my_device.p_kw' | cut -d: -f1)
check "device: the thermostat switches the element on and off" \
  "[ -n '$col' ] && awk -F, -v c='$col' 'NR > 1 { if (\$c == 0) off = 1; else if (\$c == 3) on = 1 } END { exit !(on && off) }' '$run/timeseries.csv'"

run="$WORK/my_planner/build/test-run"
check "planner: its event is in events.csv" "grep -q ',planner,plan,\"day 0: base 12.000 kW, batteries +0.219 kW' '$run/events.csv'"
# p_base_kw 12 and 5 kWh (SoC 0.5 to 0.6 of 50 kWh) drawn at 0.95 over 24 h: 12.219 kW.
check "planner: its plan is the dispatch of every period (12.219 kW)" \
  "awk -F, 'NR > 1 { n++; if (\$2 < 12.2192 || \$2 > 12.2194) bad++ } END { exit !(n == 288 && !bad) }' '$run/tracking_errors.csv'"

EVGRID_PLUGIN_PATH="$WORK/my_estimator/build/plugins" "$E" plugins > env_plugins.txt 2>&1
check "EVGRID_PLUGIN_PATH: evgrid plugins lists the estimator" "grep -Eq '^estimator +my_estimator ' env_plugins.txt"

# The build tree's evgrid finds the data the same way (<build>/share/evgrid, links to the sources).
check "the build tree has share/evgrid/{grids,traces,scenarios}" \
  "[ -L '$BUILD/share/evgrid/grids' ] && [ -f '$BUILD/share/evgrid/traces/default/office_load.csv' ] && [ -f '$BUILD/share/evgrid/scenarios/default.toml' ]"
"$BUILD/bin/evgrid" run "$WORK/my_device/test/my_device.toml" --plugin-path "$WORK/my_device/build/plugins" \
  -o build-tree-run -q > build_tree_run.log 2>&1
check "the build tree's evgrid runs a scenario outside the tree with the shipped traces" \
  "grep -q '\"status\": \"finished\"' build-tree-run/metrics.json" || cat build_tree_run.log

# A plugin installed into evgrid's own prefix is found without any path.
"$CMAKE" --install "$WORK/my_forecaster/build" --prefix "$P" > install_plugin.log 2>&1
check "the forecaster installs into the prefix" "[ -f '$P/lib/evgrid/plugins/evgrid_forecaster_my_forecaster.so' ]"
check "the installed forecaster has the run paths \$ORIGIN/../.. and the SDK's lib" \
  "readelf -d '$P/lib/evgrid/plugins/evgrid_forecaster_my_forecaster.so' | grep -q 'R.*PATH.*\[\$ORIGIN/\.\./\.\.:$P/lib\]'"
"$E" plugins > plugins_after.txt 2>&1
check "evgrid plugins lists the installed forecaster without a path" "grep -Eq '^forecaster +my_forecaster ' plugins_after.txt"

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
