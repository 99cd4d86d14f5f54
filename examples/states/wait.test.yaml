# A state test: one state implementation with parameter values, on simulated time. Its outcomes
# become the outcomes of the run.
format: 1
name: Wait finishes on the first tick after its time
run:
  state: Wait
parameters:
  seconds: 2.25
expect:
  outcome: done
  events:
    - entered /Wait
    # ticked at 10 Hz: the first tick at or after 2.25 s is at 2.3 s
    - {event: exited, path: /Wait, outcome: done, at: 2.3}
