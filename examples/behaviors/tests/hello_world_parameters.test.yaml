# Behavior parameters, and events pinned to their simulated time.
format: 1
name: Hello World with a warning tone and a long pause
run:
  behavior: ../hello_world.yaml
parameters:
  greeting: Stand clear!
  tone: warning
  pause: 9.5
time_limit: 10
expect:
  outcome: finished
  events:
    - {event: log, path: /greet, severity: warning, message: Stand clear!}
    - {event: exited, path: /wait, outcome: done, at: 9.5}
    - {event: finished, outcome: finished, at: 9.5}
