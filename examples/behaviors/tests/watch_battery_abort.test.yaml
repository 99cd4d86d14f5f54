# The operator forces 'abort' at the alert. Leaving the priority container with 'abort' requires
# full autonomy, so that outcome waits too, until the operator confirms it.
format: 1
name: Watch Battery aborted by the operator
run:
  behavior: ../watch_battery.yaml
operator:
  - on: requested /drive_and_watch/watch/alert/ask
    do: force
    path: /drive_and_watch/watch/alert/ask
    outcome: abort
  - on: requested /drive_and_watch/watch/alert abort
    do: confirm
expect:
  outcome: aborted
  events:
    - exited /drive_and_watch/watch/alert/ask abort
    - {event: requested, path: /drive_and_watch/watch/alert, outcome: abort, level: full}
    - exited /drive_and_watch aborted
    - finished aborted
