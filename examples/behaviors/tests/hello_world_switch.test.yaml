# Runtime modification: the operator locks the running state, switches the behavior to a new
# version and unlocks; the new version goes on from the locked state. A switch without a lock is
# refused.
format: 1
name: Hello World switched to version 2 while it waits
run:
  behavior: ../hello_world.yaml
parameters:
  pause: 4
operator:
  - at: 1
    do: switch
    file: hello_world_v2.yaml
    refused: lock
  - at: 2
    do: lock
  - do: switch
    file: hello_world_v2.yaml
    parameters:
      pause: 4
  - at: 3
    do: unlock
expect:
  outcome: finished
  events:
    - locked /wait
    - exited /wait done
    - log /goodbye See you soon.
    - finished finished
