# A locked state keeps running, but its outcome is held until the operator unlocks it.
format: 1
name: Hello World held at the wait by a lock
run:
  behavior: ../hello_world.yaml
operator:
  - at: 0.2
    do: lock
    path: /wait
  - on: held /wait done
    after: 3
    do: unlock
  - do: lock
    path: /greet
    refused: not active
expect:
  outcome: finished
  events:
    - locked /wait
    - {event: held, path: /wait, outcome: done, at: 0.5}
    - {event: unlocked, path: /wait, at: 3.5}
    - exited /wait done
    - finished finished
