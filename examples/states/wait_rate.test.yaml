# The tick rate of the state under test, like 'rate:' on a state of a document.
format: 1
name: Wait at 100 Hz finishes on time
run:
  state: Wait
  rate: 100
parameters:
  seconds: 2.25
expect:
  outcome: done
  events:
    - {event: finished, outcome: done, at: 2.25}
