# A breakpoint makes every outcome of a state wait for the operator, whatever the autonomy level.
format: 1
name: Hello World stops at a breakpoint before the goodbye
run:
  behavior: ../hello_world.yaml
autonomy: full
operator:
  - do: breakpoint
    path: /goodbye
  - on: requested /goodbye done
    after: 2
    do: confirm
    path: /goodbye
expect:
  outcome: finished
  events:
    - {event: requested, path: /goodbye, outcome: done, at: 0.5}
    - {event: exited, path: /goodbye, outcome: done, at: 2.5}
