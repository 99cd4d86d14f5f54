#!/usr/bin/env bash
# `tandem test` end to end: one line per test, the closing line, exit codes, JUnit XML, discovery.
# Usage: command_test.sh TANDEM_BINARY SOURCE_DIR [PATROL_PLUGIN]
# PATROL_PLUGIN: the tutorial's compiled Patrol (patrol.so), for `run: compiled:`.
set -u
tandem=$1
src=$2
patrol=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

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
line() { if grep -qx -- "$2" <<<"$out"; then pass "$1"; else fail "$1: no line '$2' in"; echo "$out" | sed 's/^/     /'; fi; }

cp "$src/examples/behaviors/hello_world.yaml" "$work/hello.yaml"
mkdir -p "$work/suite/nested"
cat >"$work/suite/pass.test.yaml" <<'YAML'
format: 1
name: passes
run: {behavior: ../hello.yaml}
expect: {outcome: finished}
YAML
cat >"$work/suite/nested/also.test.yaml" <<'YAML'
format: 1
name: passes too
run: {state: Wait}
parameters: {seconds: 600}
expect: {outcome: done}
YAML
cat >"$work/suite/nested/notes.yaml" <<'YAML'
not a test: it does not end in .test.yaml
YAML
cat >"$work/fail.test.yaml" <<'YAML'
format: 1
name: fails
run: {behavior: hello.yaml}
expect: {outcome: finished, events: [log /goodbye See you]}
YAML
cat >"$work/bad.test.yaml" <<'YAML'
format: 1
run: {behaviour: hello.yaml}
expect: {outcome: finished}
YAML

# --- passing ---------------------------------------------------------------------------------------
expect "a directory of passing tests exits 0" 0 "$tandem" test "$work/suite"
line "one line per test, found recursively" "PASS  passes too  ($work/suite/nested/also.test.yaml, 600.000 s simulated)"
line "the closing line" "2 passed, 0 failed"
[ "$(grep -c '^PASS' <<<"$out")" -eq 2 ] && pass "only *.test.yaml files are tests" || fail "only *.test.yaml files are tests"

# --- failing ---------------------------------------------------------------------------------------
expect "a failing test exits 1" 1 "$tandem" test "$work/suite" "$work/fail.test.yaml"
line "the failing test's line" "FAIL  fails  ($work/fail.test.yaml, 0.500 s simulated)"
contains "what differed, where" "$work/fail.test.yaml:4:38: event 1 of 1: expected 'log /goodbye See you', got no such event"
contains "the events around it" "0.500 s  log info /goodbye: Goodbye."
line "the closing line counts the failure" "2 passed, 1 failed"

# --- invalid ---------------------------------------------------------------------------------------
expect "an invalid test file exits 2" 2 "$tandem" test "$work/fail.test.yaml" "$work/bad.test.yaml"
contains "the diagnostic with file, line and column" \
  "$work/bad.test.yaml:2:7: error: 'behaviour' is not a key of run: did you mean 'behavior'? [unknown-key]"
line "invalid files count as failed" "0 passed, 2 failed"
expect "a path that does not exist exits 2" 2 "$tandem" test "$work/nothing-here"
contains "and says so" "there is no file or directory here"
mkdir -p "$work/empty"
expect "no test file at all exits 2" 2 "$tandem" test "$work/empty"
contains "and says so" "no test file (*.test.yaml) found"

# --- JUnit -----------------------------------------------------------------------------------------
expect "--junit writes the report" 2 "$tandem" test "$work/suite" "$work/fail.test.yaml" "$work/bad.test.yaml" \
  --junit "$work/report.xml"
out=$(cat "$work/report.xml" 2>/dev/null)
contains "the suite's counts" '<testsuite name="tandem" tests="4" failures="1" errors="1"'
contains "a passed test case" '<testcase name="passes"'
contains "a failure element" '<failure message="'
contains "an error element" '<error message="'
if command -v python3 >/dev/null; then
  if python3 -c "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])" "$work/report.xml"; then
    pass "the report is well-formed XML"
  else
    fail "the report is well-formed XML"
  fi
fi
expect "--junit into a directory that does not exist exits 2" 2 "$tandem" test "$work/suite" --junit "$work/no/dir/r.xml"

# --- plugins ---------------------------------------------------------------------------------------
expect "--plugin-path is understood" 0 "$tandem" --plugin-path "$work/empty" test "$work/suite"

# --- compiled behaviors ----------------------------------------------------------------------------
cat >"$work/compiled.test.yaml" <<'YAML'
format: 1
name: compiled patrol
run: {compiled: Patrol}
parameters: {checkpoints: 1}
expect: {outcome: done, outputs: {surveyed: 1}}
YAML
cat >"$work/misspelled.test.yaml" <<'YAML'
format: 1
run:
  compiled: Patrl
expect: {outcome: done}
YAML
expect "run: compiled: without a behavior plugin exits 2" 2 env -u TANDEM_BEHAVIOR_PATH "$tandem" test "$work/compiled.test.yaml"
contains "and says where plugins come from" "no behavior plugin is loaded"
if [ -n "$patrol" ]; then
  expect "--behavior-path FILE loads the compiled behavior" 0 "$tandem" test "$work/compiled.test.yaml" --behavior-path "$patrol"
  line "its line" "PASS  compiled patrol  ($work/compiled.test.yaml, 0.900 s simulated)"
  cat >"$work/document.test.yaml" <<YAML
format: 1
name: patrol document
run: {behavior: $src/examples/t02_compiled_behavior/patrol.yaml}
parameters: {checkpoints: 1}
expect: {outcome: done, outputs: {surveyed: 1}}
YAML
  expect "a document using a manual section's state, without its plugin, is invalid" 2 \
    env -u TANDEM_BEHAVIOR_PATH "$tandem" test "$work/document.test.yaml"
  expect "and passes with the plugin on the behavior path" 0 "$tandem" test "$work/document.test.yaml" --behavior-path "$patrol"
  expect "so does TANDEM_BEHAVIOR_PATH, with a directory" 0 env TANDEM_BEHAVIOR_PATH="$(dirname "$patrol")" "$tandem" test "$work/compiled.test.yaml"
  expect "an unknown compiled behavior exits 2" 2 "$tandem" test "$work/misspelled.test.yaml" --behavior-path "$patrol"
  contains "with the closest one, at its line" \
    "$work/misspelled.test.yaml:3:3: error: there is no compiled behavior 'Patrl': did you mean 'Patrol'? (compiled behaviors on the behavior path: Patrol) [behavior-unknown]"
  expect "a behavior path entry that does not exist is a warning" 0 "$tandem" test "$work/compiled.test.yaml" \
    --behavior-path "$work/nothing-here" --behavior-path "$patrol"
  contains "on stderr" "warning: $work/nothing-here: behavior search path entry does not exist"
fi

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
