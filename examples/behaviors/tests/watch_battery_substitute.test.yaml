# The drive talks to the robot's base: a substitute by path arrives after one second, before the
# battery runs low, and the watch never alerts.
format: 1
name: Watch Battery with the drive substituted
run:
  behavior: ../watch_battery.yaml
substitutes:
  - path: /drive_and_watch/drive
    outcome: done
    after: 1
expect:
  outcome: arrived
  outputs:
    battery: 50
  events:
    - log /drive_and_watch/drive substitute for Wait
    - {event: exited, path: /drive_and_watch/drive, outcome: done, at: 1}
    - finished arrived
