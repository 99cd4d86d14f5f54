#!/usr/bin/env bash
# End to end with separate processes: `tandem onboard` serves a library in a temporary directory on
# an ephemeral port; `tandem op` starts, watches, confirms, forces, locks, switches to a modified
# copy of an example, reads userdata and is refused where its role says so; SIGTERM stops the
# onboard cleanly. Every process started here is killed on exit, whatever happened.
#
#   cli_test.sh TANDEM_BINARY SOURCE_DIR
tandem=$1
source_dir=$2
name=cli-test
# shellcheck source=../support/cli.sh
. "$source_dir/tests/support/cli.sh"
logs=(onboard.log watch.log)

# ---- the robot's side ----------------------------------------------------------------------------

tokens=$work
make_tokens "$work" 3f9a0c2e
mkdir "$work/library" "$work/edits"
cp "$source_dir"/examples/behaviors/*.yaml "$work/library/"
# Hello World may wait up to 10 s; the steps below take longer than that on a loaded machine (under
# ASan), so the robot's copy may wait 5 minutes: the test ends each wait itself.
sed -i 's/^    max: 10$/    max: 300/' "$work/library/hello_world.yaml"
grep -q "max: 300" "$work/library/hello_world.yaml" || fail "hello_world.yaml's pause has no 'max: 10' to raise"
write_ask_then_hold "$work/library/ask_then_hold.yaml"

"$tandem" onboard --port 0 --port-file "$work/port" --tokens "$work/tokens" --library "$work/library" \
  --robot cli-robot >"$work/onboard.log" 2>&1 &
onboard=$!
pids+=("$onboard")
wait_for_port "$work/port"
url="ws://127.0.0.1:$port/"

# An observer watches everything from here on.
"$tandem" op --connect "$url" --token-file "$work/observer.token" watch >"$work/watch.log" 2>&1 &
watcher=$!
pids+=("$watcher")

# ---- who may connect, who may command ------------------------------------------------------------

expect 3 stranger status
contains "refused by the robot"
expect 0 observer status
contains "no behavior runs"
expect 1 observer start "Ask Then Hold"
contains "an observer commands nothing"
contains "[role]"
expect 1 operator start "Ask Then Hold"
contains "needs the supervisor role"
expect 1 supervisor start "No Such Behavior"
contains "send the whole document"
contains "[unknown_behavior]"

# ---- start, the autonomy gate, confirm, userdata, force ------------------------------------------

expect 0 supervisor start "Ask Then Hold" --autonomy high
contains "accepted"
eventually status_shows "active /ask" || fail "the behavior does not run: $out"
op observer status
contains "behavior 'Ask Then Hold'"
contains "autonomy high"
eventually watch_shows "request /ask" || fail "no outcome request in the watch"

expect 1 observer confirm
contains "an observer commands nothing"
expect 0 operator confirm
eventually status_shows "active /hold" || fail "the confirmation did not take the outcome: $out"
eventually watch_shows "transition /ask outcome #0" || fail "the watch shows no transition"

operate_ask_then_hold

# ---- lock and switch to a modified copy of an example --------------------------------------------

expect 0 supervisor start "Hello World" -p pause=120
eventually status_shows "active /wait" || fail "Hello World does not wait: $out"
sed 's/text: Goodbye\./text: Goodbye from the new version./' "$work/library/hello_world.yaml" \
  >"$work/edits/hello_world.yaml"
grep -q "Goodbye from the new version" "$work/edits/hello_world.yaml" || fail "the edit did not apply"

expect 1 supervisor switch "$work/edits/hello_world.yaml"
contains "[lock]"
contains "[switch_condition]"
expect 1 operator lock /wait
contains "needs the supervisor role"
expect 0 supervisor lock /wait
eventually status_shows "active /wait (locked)" || fail "not locked: $out"
op observer status
before=$(grep -o "id [0-9]*" <<<"$out")
expect 1 operator switch "$work/edits/hello_world.yaml"
contains "needs the supervisor role"
expect 0 supervisor switch "$work/edits/hello_world.yaml"
contains "sending a patch"
contains "accepted"
op observer status
after=$(grep -o "id [0-9]*" <<<"$out")
[ -n "$after" ] && [ "$before" != "$after" ] || fail "the behavior id did not change: $before -> $after"
contains "active /wait (locked)"
eventually watch_shows "status switched Hello World" || fail "the watch shows no switch"
expect 0 supervisor unlock
expect 0 operator force done
eventually watch_shows "Goodbye from the new version." || fail "the new version's state did not run"
eventually watch_shows "status finished Hello World: finished" || fail "Hello World did not finish"

# ---- a whole document the robot does not have ----------------------------------------------------

sed 's/^name: Hello World/name: Hello Again/' "$work/library/hello_world.yaml" \
  >"$work/edits/hello_again.yaml"
expect 0 supervisor start --file "$work/edits/hello_again.yaml" -p pause=120
eventually status_shows "behavior 'Hello Again'" || fail "the sent document does not run: $out"

# ---- a clean stop --------------------------------------------------------------------------------

kill -TERM "$onboard"
for _ in $(seq 200); do
  kill -0 "$onboard" 2>/dev/null || break
  sleep 0.1
done
kill -0 "$onboard" 2>/dev/null && fail "the onboard did not stop on SIGTERM"
wait "$onboard"
stopped=$?
[ "$stopped" -eq 0 ] || fail "the onboard exited $stopped after SIGTERM"
grep -qF "stopping" "$work/onboard.log" || fail "the onboard did not say it stops"
eventually watch_shows "status finished Hello Again: preempted" || fail "the running behavior was not preempted"
"$tandem" op --connect "$url" --token-file "$work/observer.token" --timeout 1 status >/dev/null 2>&1
code=$?
[ "$code" -eq 3 ] || fail "tandem op reached a stopped onboard (exit $code)"

# watch ends cleanly on SIGTERM too.
kill -TERM "$watcher"
wait "$watcher"
watched=$?
[ "$watched" -eq 0 ] || fail "tandem op watch exited $watched after SIGTERM"
echo "PASS"
