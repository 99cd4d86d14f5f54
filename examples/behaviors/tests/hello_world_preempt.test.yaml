# The operator preempts the behavior while it waits: every active state ends with 'preempted'.
format: 1
name: Hello World preempted while it waits
run:
  behavior: ../hello_world.yaml
parameters:
  pause: 5
operator:
  - at: 1
    do: preempt
expect:
  status: preempted
  events:
    - entered /wait
    - feedback preempt accepted
    - {event: preempted, at: 1}
