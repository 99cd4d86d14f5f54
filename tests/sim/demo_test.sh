#!/usr/bin/env bash
# `tandem demo` end to end: the onboard on the simulated site, the station and a scripted operator
# as processes over the real link. Fig. 5 with the operator: CP 1, 2 and 4 measured truly, CP 3
# skipped, two switches, one start, the same onboard process throughout; without the operator the
# mission fails at CP 3; a second site from files; the interactive demo serves the UI until Ctrl-C.
# Usage: demo_test.sh TANDEM_BINARY SOURCE_DIR
set -u
tandem=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
pass() { echo "ok   $1"; }
fail() { failures=$((failures + 1)); echo "FAIL $1"; }
check() { # NAME JQ_EXPRESSION FILE
  if jq -e "$2" "$3" >/dev/null; then pass "$1"; else fail "$1: jq '$2' on"; cat "$3"; fi
}
cd "$src"

# --- Fig. 5, with the operator's actions ---------------------------------------------------------
timeout 300 "$tandem" demo --headless --operator examples/sim/fig5_operator.yaml --summary "$work/fig5.json" \
  >"$work/fig5.out" 2>&1
rc=$?
if [ "$rc" -eq 0 ]; then pass "Fig. 5 runs as the script expects"; else fail "Fig. 5 exit $rc"; cat "$work/fig5.out"; fi
check "Fig. 5: the mission finishes" '.outcome == "done" and .ok' "$work/fig5.json"
check "Fig. 5: CP 1, 2 and 4 measured with their true readings" \
  '[.checkpoints.cp1, .checkpoints.cp2, .checkpoints.cp4] | all(.status == "measured" and .true and .reading == .true_reading)' \
  "$work/fig5.json"
check "Fig. 5: CP 3 reported skipped" '.checkpoints.cp3.status == "skipped"' "$work/fig5.json"
check "Fig. 5: two switches" '.switches == 2' "$work/fig5.json"
check "Fig. 5: the engine never restarted (one start, the same onboard process)" \
  '.starts == 1 and .onboard_alive and (.onboard_pid > 0)' "$work/fig5.json"
check "Fig. 5: the right machine is shut down" '.shut_down == ["boiler 4"]' "$work/fig5.json"
for row in "a " "b " "c " "d "; do
  if grep -q "^$row" "$work/fig5.out"; then pass "the timeline has row ${row% }"; else fail "no row ${row% }"; fi
done
if grep -q "Misses to detect failure, proposes success" "$work/fig5.out"; then
  pass "the timeline reads like Fig. 5"
else
  fail "the timeline lacks Fig. 5's words"
fi

# --- Fig. 5 without the operator: the mission fails as the paper says ----------------------------
timeout 300 "$tandem" demo --headless --operator examples/sim/fig5_no_operator.yaml --summary "$work/alone.json" \
  >"$work/alone.out" 2>&1
rc=$?
if [ "$rc" -eq 0 ]; then pass "without the operator it runs as expected"; else fail "alone exit $rc"; cat "$work/alone.out"; fi
check "without the operator the mission fails at CP 3" \
  '.outcome == "failed" and .checkpoints.cp3.status == "pending" and .checkpoints.cp4.status == "pending"' \
  "$work/alone.json"

# --- another site and timeline, from files -------------------------------------------------------
timeout 300 "$tandem" demo --headless --operator tests/sim/data/two_rooms_operator.yaml --summary "$work/rooms.json" \
  >"$work/rooms.out" 2>&1
rc=$?
if [ "$rc" -eq 0 ]; then pass "the two-room site runs as expected"; else fail "two rooms exit $rc"; cat "$work/rooms.out"; fi
check "the two-room valve is measured truly" '.checkpoints.valve.status == "measured" and .checkpoints.valve.true' \
  "$work/rooms.json"
if grep -q "replanned via" "$work/rooms.out"; then pass "the robot replanned on its own"; else fail "no replan"; fi

# --- a script that expects something else fails, and says why -----------------------------------
sed 's/outcome: done/outcome: failed/' tests/sim/data/two_rooms_operator.yaml >tests/sim/data/.wrong_expectation.yaml
timeout 300 "$tandem" demo --headless --operator tests/sim/data/.wrong_expectation.yaml >"$work/wrong.out" 2>&1
rc=$?
rm -f tests/sim/data/.wrong_expectation.yaml
if [ "$rc" -eq 1 ] && grep -q "PROBLEM: the mission ended with 'done', the script expects 'failed'" "$work/wrong.out"; then
  pass "an unmet expectation fails the run with the reason"
else
  fail "an unmet expectation (exit $rc)"; tail -5 "$work/wrong.out"
fi

# --- bad files are refused before anything starts ------------------------------------------------
printf 'format: 1\nmission: x.yaml\nsteps:\n  - when: {entered: go}\n' >"$work/bad_operator.yaml"
out=$("$tandem" demo --headless --operator "$work/bad_operator.yaml" 2>&1)
rc=$?
if [ "$rc" -eq 2 ] && grep -q "bad_operator.yaml:4:21: 'entered' is a state's path" <<<"$out"; then
  pass "a bad operator script is refused with its line and column"
else
  fail "bad operator script (exit $rc): $out"
fi
out=$("$tandem" demo --ui "$work/nowhere" 2>&1)
rc=$?
if [ "$rc" -eq 2 ] && grep -q "no built UI" <<<"$out"; then pass "no UI: a clear error"; else fail "no UI (exit $rc): $out"; fi

# --- interactive: serves the UI, prints the address, stops on Ctrl-C ------------------------------
mkdir -p "$work/ui"
echo '<!doctype html><title>tandem test ui</title>' >"$work/ui/index.html"
"$tandem" demo --ui "$work/ui" --port 0 >"$work/interactive.out" 2>&1 &
demo=$!
url=""
for _ in $(seq 1 200); do
  url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$work/interactive.out" | head -1)
  [ -n "$url" ] && break
  sleep 0.1
done
if [ -n "$url" ] && curl -sf "$url" | grep -q "tandem test ui"; then
  pass "the interactive demo serves the UI at the address it prints"
else
  fail "interactive demo: no UI at '$url'"; cat "$work/interactive.out"
fi
token=$(sed -n 's/^  token  \([0-9a-f]*\).*/\1/p' "$work/interactive.out")
connected=""
for _ in $(seq 1 200); do
  if [ -n "$token" ] && curl -sf -H "Authorization: Bearer $token" "${url}api/status" | grep -q '"connected": *true'; then
    connected=yes
    break
  fi
  sleep 0.1
done
if [ -n "$connected" ]; then
  pass "its station is connected to the robot, with the token it prints"
else
  fail "interactive demo: station not connected (token '$token')"
fi
kill -INT "$demo"
wait "$demo"
rc=$?
if [ "$rc" -eq 0 ]; then pass "Ctrl-C stops the demo"; else fail "Ctrl-C: exit $rc"; fi

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
