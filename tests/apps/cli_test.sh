#!/usr/bin/env bash
# The `tandem` command end to end: check, states, fmt, run (with scripted operator answers), help.
# Usage: cli_test.sh TANDEM_BINARY SOURCE_DIR
set -u
tandem=$1
src=$2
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

# --- check ---------------------------------------------------------------------------------------
for f in "$src"/examples/behaviors/*.yaml; do
  expect "check $(basename "$f")" 0 "$tandem" check "$f"
done
cat >"$work/broken.yaml" <<'DOC'
format: 1
name: Broken
description: refers to a state that is not there
author: tests
interface: {outcomes: [done]}
root:
  container: state_machine
  initial: first
  states:
    - name: first
      implementation: Log
      parameters: {text: hi}
      transitions: {done: nowhere}
DOC
expect "check reports errors with exit 1" 1 "$tandem" check "$work/broken.yaml"
if grep -qE 'broken\.yaml:13:[0-9]+: error: .*\[transition-target-unknown\]' <<<"$out"; then
  pass "check prints file:line:column: severity: message [code]"
else
  fail "check prints file:line:column: severity: message [code]"
fi
contains "check names the unknown target" "nowhere"
expect "check --json" 1 "$tandem" check --json "$work/broken.yaml"
if python3 -c 'import json,sys; d=json.loads(sys.stdin.read()); assert d and d[0]["severity"]=="error" and d[0]["line"]>0' <<<"$out" 2>/dev/null; then
  pass "check --json prints parseable diagnostics"
else
  fail "check --json prints parseable diagnostics"
fi
expect "check of a missing file exits 2" 2 "$tandem" check "$work/missing.yaml"
printf 'format: 1\nname: [unclosed\n' >"$work/garbage.yaml"
expect "check of garbage exits 1" 1 "$tandem" check "$work/garbage.yaml"
contains "garbage is reported with its line" "garbage.yaml:"

# --- states --------------------------------------------------------------------------------------
expect "states lists the library" 0 "$tandem" states
contains "states lists Wait" "Wait"
expect "states NAME shows one state" 0 "$tandem" states Wait
contains "states Wait shows its parameter" "seconds"
expect "states --json" 0 "$tandem" states --json
if python3 -c 'import json,sys; d=json.loads(sys.stdin.read()); assert any(s["name"]=="Input" for s in d["states"])' <<<"$out" 2>/dev/null; then
  pass "states --json is the library as JSON"
else
  fail "states --json is the library as JSON"
fi
expect "states of an unknown name exits 1" 1 "$tandem" states Wiat
contains "states suggests the closest name" "did you mean 'Wait'"

# --- fmt -----------------------------------------------------------------------------------------
cp "$src/examples/behaviors/hello_world.yaml" "$work/hello.yaml"
expect "fmt rewrites an example" 0 "$tandem" fmt "$work/hello.yaml"
cp "$work/hello.yaml" "$work/canonical.yaml"
expect "a formatted file is in canonical form" 0 "$tandem" fmt --check "$work/hello.yaml"
sed -i 's/^name: \(.*\)$/name:     \1   /' "$work/hello.yaml"
expect "fmt --check finds a non-canonical file" 1 "$tandem" fmt --check "$work/hello.yaml"
expect "fmt rewrites it" 0 "$tandem" fmt "$work/hello.yaml"
if cmp -s "$work/hello.yaml" "$work/canonical.yaml"; then pass "fmt restores the canonical bytes"; else fail "fmt restores the canonical bytes"; fi
expect "fmt leaves a broken file alone" 1 "$tandem" fmt "$work/garbage.yaml"
if grep -q "unclosed" "$work/garbage.yaml"; then pass "the broken file is unchanged"; else fail "the broken file is unchanged"; fi

# --- run: every example, the terminal operator's answers scripted on stdin -----------------------
run_example() { # NAME ANSWERS EXPECTED_OUTCOME ARGS...
  local name=$1 answers=$2 outcome=$3
  shift 3
  out=$(printf "$answers" | timeout 60 "$tandem" run "$src/examples/behaviors/$name.yaml" --simulated-time "$@" 2>&1)
  local got=$?
  if [ "$got" -eq 0 ] && grep -qx "finished: $outcome" <<<"$out"; then
    pass "run $name -> $outcome"
  else
    fail "run $name -> $outcome (exit $got)"
    echo "$out" | tail -15 | sed 's/^/     /'
  fi
}
run_example hello_world '' finished
run_example collect_samples '5\n' collected --autonomy high
run_example collect_samples '12\n\n\n' collected --autonomy low
run_example watch_battery '\n' arrived --autonomy low
run_example inspect_site '3\n' done --autonomy high
# The paper's mission on the simulated site (docs/sim.md): on a quiet day it goes alone at full
# autonomy; with the events of Fig. 5 and nobody to help it fails at CP 3.
export TANDEM_SIM_SITE="$src/examples/sim/earthquake_site.yaml"
run_example site_patrol '' done --autonomy full
TANDEM_SIM_TIMELINE="$src/examples/sim/fig5_timeline.yaml" run_example site_patrol '' failed --autonomy full
unset TANDEM_SIM_SITE

# Any outcome the behavior declares is a successful run, the unhappy ones too.
out=$(printf '0\n' | timeout 60 "$tandem" run "$src/examples/behaviors/collect_samples.yaml" --simulated-time 2>&1)
code=$?
if grep -qx "finished: cancelled" <<<"$out" && [ "$code" -eq 0 ]; then
  pass "run exits 0 for every outcome of the behavior"
else
  fail "run exits 0 for every outcome of the behavior (exit $code)"
  echo "$out" | tail -5 | sed 's/^/     /'
fi

out=$(printf '' | timeout 60 "$tandem" run "$src/examples/behaviors/collect_samples.yaml" --simulated-time 2>&1)
code=$?
if [ "$code" -eq 1 ] && grep -q "no answer on standard input: preempting" <<<"$out"; then
  pass "run preempts when standard input has no answer left (exit 1)"
else
  fail "run preempts when standard input has no answer left (exit $code)"
  echo "$out" | tail -5 | sed 's/^/     /'
fi
expect "run with a parameter of the wrong type exits 2" 2 "$tandem" run "$src/examples/behaviors/hello_world.yaml" -p pause=slow
expect "run of a broken document exits 2" 2 "$tandem" run "$work/broken.yaml"

# Ctrl-C preempts cleanly. (A script's background jobs ignore SIGINT, so the test sends SIGTERM,
# which the command handles the same way.)
mkfifo "$work/stdin"
"$tandem" run "$src/examples/behaviors/collect_samples.yaml" <"$work/stdin" >"$work/ctrlc.log" 2>&1 &
pid=$!
exec 3>"$work/stdin"
for _ in $(seq 50); do grep -q "asks for" "$work/ctrlc.log" && break; sleep 0.1; done
kill -TERM "$pid"
wait "$pid"
code=$?
exec 3>&-
if [ "$code" -eq 1 ] && grep -q "finished: preempted" "$work/ctrlc.log"; then pass "Ctrl-C preempts the behavior cleanly"; else fail "Ctrl-C preempts (exit $code)"; tail -5 "$work/ctrlc.log"; fi

# --- help and bad options ------------------------------------------------------------------------
for cmd in check states run fmt onboard op; do
  expect "$cmd --help" 0 "$tandem" "$cmd" --help
done
expect "an unknown option is an error" 109 "$tandem" check --frobnicate x.yaml
contains "the error names the option" "frobnicate"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
