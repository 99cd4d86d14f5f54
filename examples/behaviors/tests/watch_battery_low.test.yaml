# At autonomy high the low-battery alert waits for the operator; while it waits, the priority
# container pauses the drive, so the drive arrives later by the time the operator took.
format: 1
name: Watch Battery waits for the operator on a low battery
run:
  behavior: ../watch_battery.yaml
inputs:
  battery: 50
parameters:
  drive_seconds: 2
operator:
  - on: requested /drive_and_watch/watch/alert/ask resume
    after: 4
    do: confirm
    path: /drive_and_watch/watch/alert/ask
expect:
  outcome: arrived
  outputs:
    battery: 40
  events:
    - {event: requested, path: /drive_and_watch/watch/alert/ask, outcome: resume, level: high, at: 0.6}
    - {event: exited, path: /drive_and_watch/watch/alert/ask, outcome: resume, at: 4.6}
    - {event: exited, path: /drive_and_watch/drive, outcome: done, at: 6}
    - finished arrived
