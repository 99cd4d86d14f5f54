#!/usr/bin/env bash
# `tandem codegen` end to end: generate, regenerate unchanged, keep an edited manual section across a
# model change, refuse an edit outside the sections, check against the library (and against the
# states of a built behavior plugin), extract the model from a source and from a plugin.
# Usage: cli_test.sh TANDEM_BINARY SOURCE_DIR PLUGIN_DIR
set -u
tandem=$1
src=$2
plugins=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
export TANDEM_PLUGIN_PATH= TANDEM_BEHAVIOR_PATH=

pass() { passes=$((passes + 1)); echo "ok   $1"; }
fail() { failures=$((failures + 1)); echo "FAIL $1"; }
# expect NAME WANTED_EXIT COMMAND... : runs COMMAND, keeps its output in $out, checks the exit code.
expect() {
  local name=$1 wanted=$2
  shift 2
  out=$("$@" 2>&1)
  local got=$?
  if [ "$got" -eq "$wanted" ]; then pass "$name"; else fail "$name (exit $got, wanted $wanted)"; echo "$out" | sed 's/^/     /'; fi
}
contains() { if grep -qF -- "$2" <<<"$out"; then pass "$1"; else fail "$1: no '$2' in"; echo "$out" | sed 's/^/     /'; fi; }
lacks() { if grep -qF -- "$2" <<<"$out"; then fail "$1: '$2' in"; echo "$out" | sed 's/^/     /'; else pass "$1"; fi; }

gen=$work/gen
cp "$src/examples/behaviors/hello_world.yaml" "$work/hello.yaml"

expect "generate" 0 "$tandem" codegen "$work/hello.yaml" "$src/examples/behaviors/watch_battery.yaml" -o "$gen"
contains "generate: the source" "wrote     $gen/hello_world.cpp"
contains "generate: the CMake project" "wrote     $gen/CMakeLists.txt"
[ -f "$gen/watch_battery.cpp" ] && pass "generate: one source per document" || fail "generate: one source per document"
expect "generate again" 0 "$tandem" codegen "$work/hello.yaml" -o "$gen"
contains "generate again: unchanged" "unchanged $gen/hello_world.cpp"

# An expert's code in a manual section, then a new model: both survive the regeneration.
sed -i 's|^// \[/manual helpers\]|int expert_helper(int x) { return 2 * x; }  // by hand\n&|' "$gen/hello_world.cpp"
sed -i 's|text: Goodbye.|text: See you later.|' "$work/hello.yaml"
expect "regenerate after a model change" 0 "$tandem" codegen "$work/hello.yaml" -o "$gen"
contains "regenerate: updated" "updated   $gen/hello_world.cpp"
out=$(cat "$gen/hello_world.cpp")
contains "the manual section is kept" "int expert_helper(int x) { return 2 * x; }  // by hand"
contains "the code follows the new model" '{{"text", "See you later."}}'
lacks "the old model is gone" '"Goodbye."'

# An edit outside the manual sections is refused, and the file is left as it was.
sed -i 's|"See you later."}}|"Bye."}}|' "$gen/hello_world.cpp"
before=$(md5sum <"$gen/hello_world.cpp")
expect "an edited generated part is refused" 1 "$tandem" codegen "$work/hello.yaml" -o "$gen"
contains "refused: says where" "its generated part was edited at line"
[ "$before" = "$(md5sum <"$gen/hello_world.cpp")" ] && pass "refused: the file is untouched" || fail "refused: the file is untouched"
expect "--force overwrites it" 0 "$tandem" codegen "$work/hello.yaml" -o "$gen" --force
out=$(cat "$gen/hello_world.cpp")
contains "--force keeps the manual section" "int expert_helper(int x)"
contains "--force restores the generated part" '"See you later."}}'

# The model comes back from the source, by its markers.
expect "extract from the source" 0 "$tandem" codegen --extract "$gen/hello_world.cpp"
contains "extract: the model" "text: See you later."
cp "$work/hello.yaml" "$work/canonical.yaml"
expect "fmt of the document" 0 "$tandem" fmt "$work/canonical.yaml"
canonical=$(cat "$work/canonical.yaml")
expect "extract again" 0 "$tandem" codegen --extract "$gen/hello_world.cpp"
[ "$out" = "$canonical" ] && pass "extract: the canonical document" || fail "extract: the canonical document"

# Checked against the library: a state of a manual section needs its plugin.
expect "unknown state: not generated" 1 "$tandem" codegen "$src/examples/t02_compiled_behavior/patrol.yaml" -o "$work/patrol"
contains "unknown state: named" "Survey"
contains "unknown state: what to do" "--behavior-path"
expect "with the plugin that holds it" 0 "$tandem" codegen "$src/examples/t02_compiled_behavior/patrol.yaml" -o "$work/patrol" --behavior-path "$plugins/patrol_v1.so"
expect "or without the check" 0 "$tandem" codegen "$src/examples/t02_compiled_behavior/patrol.yaml" -o "$work/unchecked" --no-check --no-cmake
[ ! -f "$work/unchecked/CMakeLists.txt" ] && pass "--no-cmake" || fail "--no-cmake"

# The model comes back from a built plugin.
expect "extract from a plugin" 0 "$tandem" codegen --extract "$plugins/patrol_v2.so"
contains "extract from a plugin: the model" 'text: "Returning to {}."'
expect "extract from a state plugin" 1 "$tandem" codegen --extract "$plugins/rescue_states.so"
contains "extract from a state plugin: says so" "is a state plugin, not a behavior plugin"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
