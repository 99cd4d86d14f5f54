# Concurrency and priority: the drive and the battery watch run side by side. At full autonomy the
# robot answers the low-battery alert alone (resume requires high), recharges, and arrives.
format: 1
name: Watch Battery recharges alone at full autonomy
run:
  behavior: ../watch_battery.yaml
autonomy: full
expect:
  outcome: arrived
  outputs:
    battery: 90
  events:
    - 'log /drive_and_watch/watch/alert/warn Battery low: 10 %'
    - exited /drive_and_watch/watch/alert/ask resume
    - exited /drive_and_watch/watch/recharge done
    - {event: exited, path: /drive_and_watch/drive, outcome: done, at: 2}
    - finished arrived
