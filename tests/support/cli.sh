# Sourced by the end-to-end shell tests (tests/onboard/cli_test.sh, tests/ocs/cli_test.sh), after
# setting `tandem` (the binary) and `name` (for the temporary directory). It makes $work, removed
# on exit with every process whose pid is in `pids` killed, whatever happened; `logs` names the
# files of $work whose end `fail` shows.
set -u

work=$(mktemp -d "${TMPDIR:-/tmp}/tandem-$name.XXXXXX")
pids=()
logs=()

cleanup() {
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

fail() {
  echo "FAIL: $*"
  for log in "${logs[@]}"; do
    [ -s "$work/$log" ] && sed "s/^/  $log: /" "$work/$log" | tail -n 40
  done
  exit 1
}

# Polls a command for up to 20 s; true as soon as it succeeds.
eventually() {
  for _ in $(seq 200); do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  return 1
}

# make_tokens DIR PREFIX: a tokens file DIR/tokens (Alice supervisor, Bob operator, Carol observer)
# and one file per role with its token (DIR/supervisor.token, ...), plus DIR/stranger.token, which
# the tokens file does not know. PREFIX (8 hex digits) makes the tokens of one DIR differ from
# another's.
make_tokens() {
  local dir=$1 prefix=$2
  mkdir -p "$dir"
  (
    umask 077
    printf '%s supervisor Alice\n%s operator Bob\n%s observer Carol\n' "${prefix}6b7d41e8a5c0f2d9e4b1a7c3" \
      "${prefix}a2f5093e6d1c8b4a7f2e5d90" "${prefix}4a1b8c3d6e5f0a9b2c7d4e1f" >"$dir/tokens"
    echo "${prefix}6b7d41e8a5c0f2d9e4b1a7c3" >"$dir/supervisor.token"
    echo "${prefix}a2f5093e6d1c8b4a7f2e5d90" >"$dir/operator.token"
    echo "${prefix}4a1b8c3d6e5f0a9b2c7d4e1f" >"$dir/observer.token"
    echo "ffffffffffffffffffffffffffffffff" >"$dir/stranger.token"
  )
}

# wait_for_port FILE: $port is the port a program wrote to FILE (its --port-file); fails after 20 s.
wait_for_port() {
  eventually test -s "$1" || fail "no port in $1"
  port=$(cat "$1")
}

# op ROLE ARGS...: tandem op at $url with ROLE's token of $tokens; its output in $out, its exit
# code in $code.
op() {
  local role=$1
  shift
  out=$("$tandem" op --connect "$url" --token-file "$tokens/$role.token" --timeout 20 "$@" 2>&1)
  code=$?
}
# expect CODE ROLE ARGS...: runs op and checks the exit code.
expect() {
  local want=$1
  shift
  op "$@"
  [ "$code" -eq "$want" ] || fail "tandem op $* exited $code, not $want: $out"
}
contains() { grep -qF -- "$1" <<<"$out" || fail "expected '$1' in: $out"; }
status_shows() {
  op observer status && grep -qF -- "$1" <<<"$out"
}
# watch_shows TEXT [LOG]: whether a watcher's log (watch.log) has TEXT.
watch_shows() { grep -qF -- "$1" "$work/${2:-watch.log}"; }

# operate_ask_then_hold: with Ask Then Hold (below) at /hold and a watcher's log in watch.log, the
# operator's commands one by one, each checked by its effect, at $url (an onboard or a station):
# userdata, pause, resume, repeat, autonomy, a refused and an accepted force that ends the behavior.
operate_ask_then_hold() {
  expect 0 operator userdata target
  contains '/hold target = "checkpoint 2"'
  expect 0 operator userdata target --state /
  contains '/ target = "checkpoint 2"'
  expect 1 operator userdata target --state /nowhere

  expect 0 operator pause
  eventually status_shows "paused" || fail "not paused: $out"
  expect 0 operator resume
  expect 0 operator repeat
  expect 0 operator autonomy low
  eventually status_shows "autonomy low" || fail "autonomy did not change: $out"
  expect 1 operator force no_such_outcome
  expect 0 operator force done --state /hold
  eventually watch_shows "status finished Ask Then Hold: finished" || fail "the behavior did not finish"
}

# A behavior that asks the operator (autonomy high), then waits long enough for anything.
write_ask_then_hold() {
  cat >"$1" <<'EOF'
format: 1
name: Ask Then Hold
description: Asks the operator, then holds until told otherwise.
author: Tandem tests
date: "2026-01-15"
interface:
  outcomes: [finished, aborted]
userdata:
  target: checkpoint 2
root:
  container: state_machine
  initial: ask
  states:
    - name: ask
      implementation: OperatorDecision
      parameters:
        outcomes: [proceed, abort]
        suggestion: proceed
      transitions: {proceed: hold, abort: aborted}
      autonomy: {proceed: high}
      rate: 20
    - name: hold
      implementation: Wait
      parameters:
        seconds: 100000
      transitions: {done: finished}
      rate: 20
EOF
}
