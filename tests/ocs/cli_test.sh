#!/usr/bin/env bash
# End to end with separate processes: `tandem onboard` runs a behavior; `tandem ocs` attaches to
# it, and `tandem op` works through the station as it does against the onboard (status, watch,
# confirm, userdata, pause, resume, autonomy, force, a start of the station's version, lock,
# switch, unlock, preempt, refusals by role), with the station's own tokens. Two watchers see the
# same events; the station killed and started again shows the right active state at once; the
# onboard killed and started again is noticed and reported; SIGTERM stops the station cleanly.
#
#   cli_test.sh TANDEM_BINARY SOURCE_DIR
tandem=$1
source_dir=$2
name=ocs-cli-test
# shellcheck source=../support/cli.sh
. "$source_dir/tests/support/cli.sh"
logs=(onboard.log ocs.log watch.log watch.json)

make_tokens "$work/robot" 3f9a0c2e
make_tokens "$work/station" 5e11c0de
mkdir "$work/library" "$work/station-library" "$work/edits"
cp "$source_dir"/examples/behaviors/*.yaml "$work/library/"
write_ask_then_hold "$work/library/ask_then_hold.yaml"
cp "$work"/library/*.yaml "$work/station-library/"
# The station's version of Hello World, edited there: a start sends the patch against the robot's.
sed 's/default: "Hello, operator!"/default: "Hello from the station!"/' "$source_dir/examples/behaviors/hello_world.yaml" \
  >"$work/station-library/hello_world.yaml"
grep -q "Hello from the station" "$work/station-library/hello_world.yaml" || fail "the edit did not apply"

start_onboard() {
  rm -f "$work/onboard.port"
  "$tandem" onboard --port "$1" --port-file "$work/onboard.port" --tokens "$work/robot/tokens" \
    --library "$work/library" --robot cli-robot >>"$work/onboard.log" 2>&1 &
  onboard=$!
  pids+=("$onboard")
  wait_for_port "$work/onboard.port"
}
start_station() {
  rm -f "$work/ocs.port"
  "$tandem" ocs --connect "$robot_url" --token-file "$work/robot/supervisor.token" --tokens "$work/station/tokens" \
    --library "$work/station-library" --robot-library "$work/library" --port "$1" --port-file "$work/ocs.port" \
    >>"$work/ocs.log" 2>&1 &
  station=$!
  pids+=("$station")
  wait_for_port "$work/ocs.port"
}
# api ROLE PATH: GET PATH of the station's HTTP API with ROLE's token; the JSON in $out.
api() { out=$(curl -sf -H "Authorization: Bearer $(cat "$work/station/$1.token")" "$http$2"); }

# ---- a behavior runs before any station ------------------------------------------------------------

start_onboard 0
robot_port=$port
robot_url="ws://127.0.0.1:$robot_port/"
url=$robot_url
tokens=$work/robot
expect 0 supervisor start "Ask Then Hold" --autonomy high
eventually status_shows "active /ask" || fail "the behavior does not run on the robot: $out"

# ---- the station attaches; op speaks to it with the station's tokens -------------------------------

start_station 0
station_port=$port
url="ws://127.0.0.1:$station_port/"
http="http://127.0.0.1:$station_port"
tokens=$work/station
eventually status_shows "active /ask" || fail "the station does not show the running behavior: $out"
contains "behavior 'Ask Then Hold'"
contains "autonomy high"

expect 3 stranger status
contains "refused by the robot"
out=$("$tandem" op --connect "$url" --token-file "$work/robot/supervisor.token" --timeout 20 status 2>&1)
code=$?
[ "$code" -eq 3 ] || fail "the station took the robot's token (exit $code): $out"
expect 1 observer confirm
contains "an observer commands nothing"
expect 1 operator lock /ask
contains "needs the supervisor role"
expect 1 operator start "Hello World"
contains "needs the supervisor role"

# Two clients at once: a watcher with paths, one with the station's JSON.
"$tandem" op --connect "$url" --token-file "$tokens/observer.token" watch >"$work/watch.log" 2>&1 &
pids+=($!)
"$tandem" op --connect "$url" --token-file "$tokens/operator.token" --json watch >"$work/watch.json" 2>&1 &
pids+=($!)
eventually watch_shows "attach: accepted" || fail "the watcher did not attach"

expect 0 operator confirm
eventually status_shows "active /hold" || fail "the confirmation did not take the outcome: $out"
eventually watch_shows "transition /ask outcome #0" || fail "the watcher shows no transition"
eventually watch_shows '"type":"transition"' watch.json || fail "the second watcher shows no transition"
eventually watch_shows '"type":"entered"' watch.json || fail "the second watcher shows no entered"

operate_ask_then_hold

# ---- a start of the station's version, lock, switch, unlock ----------------------------------------

expect 0 supervisor start "Hello World" -p pause=10
contains "the station's version"
contains "sent as a patch of 1 operation(s)"
eventually status_shows "active /wait" || fail "Hello World does not wait: $out"
eventually watch_shows "Hello from the station!" || fail "the robot did not run the station's version"

sed 's/text: Goodbye\./text: Goodbye from the new version./' "$work/station-library/hello_world.yaml" \
  >"$work/edits/hello_world.yaml"
expect 1 supervisor switch "$work/edits/hello_world.yaml"
contains "[lock]"
expect 0 supervisor lock /wait
eventually status_shows "active /wait (locked)" || fail "not locked: $out"
expect 0 supervisor switch "$work/edits/hello_world.yaml"
contains "sending a patch"
contains "accepted"
eventually watch_shows "status switched Hello World" || fail "the watcher shows no switch"
expect 0 supervisor unlock
expect 0 operator force done
eventually watch_shows "Goodbye from the new version." || fail "the new version's state did not run"
eventually watch_shows "status finished Hello World: finished" || fail "Hello World did not finish"

expect 0 supervisor start "Hello World" -p pause=10
eventually status_shows "active /wait" || fail "Hello World does not wait: $out"
expect 1 observer preempt
expect 0 operator preempt
eventually watch_shows "status finished Hello World: preempted" || fail "the behavior was not preempted"

# ---- the station restarted mid-run: the first answer shows the right state -------------------------

expect 0 supervisor start "Ask Then Hold" --autonomy full
eventually status_shows "active /hold" || fail "Ask Then Hold does not hold: $out"
kill -KILL "$station"
wait "$station" 2>/dev/null
start_station "$station_port"
expect 0 observer status
contains "active /hold"
contains "autonomy full"
api observer /api/status || fail "GET /api/status failed"
[ "$(jq .mirror.resyncs <<<"$out")" = 0 ] || fail "the restarted station needed a resync: $out"
[ "$(jq -r .mirror.name <<<"$out")" = "Ask Then Hold" ] || fail "the restarted station mirrors nothing: $out"

# ---- the onboard restarted: noticed and reported --------------------------------------------------

"$tandem" op --connect "$url" --token-file "$tokens/observer.token" watch >"$work/watch2.log" 2>&1 &
pids+=($!)
eventually watch_shows "attach: accepted" watch2.log || fail "the new watcher did not attach"
kill -KILL "$onboard"
wait "$onboard" 2>/dev/null
eventually watch_shows "lost the link to the robot" watch2.log || fail "the link loss was not reported"
start_onboard "$robot_port"
eventually watch_shows "restarted (its session numbers started again)" watch2.log ||
  fail "the robot's restart was not reported"
eventually watch_shows "is gone: the robot restarted" watch2.log || fail "the lost behavior was not reported"
eventually status_shows "no behavior runs" || fail "the station still shows a behavior: $out"
api observer /api/status || fail "GET /api/status failed"
[ "$(jq .robot.restarts <<<"$out")" = 1 ] || fail "the station counted no restart: $out"
expect 0 supervisor start "Ask Then Hold"
eventually status_shows "active /ask" || fail "no start after the robot's restart: $out"

# ---- a clean stop ---------------------------------------------------------------------------------

kill -TERM "$station"
wait "$station"
stopped=$?
[ "$stopped" -eq 0 ] || fail "the station exited $stopped after SIGTERM"
grep -qF "stopping" "$work/ocs.log" || fail "the station did not say it stops"
url=$robot_url
tokens=$work/robot
expect 0 observer status
contains "active /ask" # the robot goes on without its station
echo "PASS"
