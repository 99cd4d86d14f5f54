# An answer that does not fit the input type is refused by the state, which asks again saying why.
# Outputs computed in floating point are compared within a tolerance.
format: 1
name: Collect Samples asks again after a bad answer
run:
  behavior: ../collect_samples.yaml
parameters:
  sample_weight: 0.3
operator:
  - on: input /ask_count
    do: answer
    value: lots
  - on: {event: input, path: /ask_count, data: {attempt: 2}}
    do: answer
    value: 2
expect:
  outcome: collected
  outputs:
    payload: 0.6
  tolerance: 1e-9
  events:
    - {event: input, path: /ask_count, data: {attempt: 1}}
    - {event: input, path: /ask_count, data: {attempt: 2}}
    - exited /ask_count received
    - 'log /report Payload: 0.6'
