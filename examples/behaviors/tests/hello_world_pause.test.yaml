# Pause and resume: time spent paused does not count for the wait.
format: 1
name: Hello World paused for ten seconds
run:
  behavior: ../hello_world.yaml
parameters:
  pause: 2
operator:
  - at: 0.5
    do: pause
  - after: 10
    do: resume
  - at: 11
    do: resume
    refused: not paused
expect:
  outcome: finished
  events:
    - {event: paused, at: 0.5}
    - {event: resumed, at: 10.5}
    - {event: exited, path: /wait, outcome: done, at: 12}
