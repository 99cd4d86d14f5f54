# The operator forces an outcome the robot would not take: the confirmation's suggestion is
# 'proceed', the operator forces 'abort' instead.
format: 1
name: Collect Samples aborted by a forced outcome
run:
  behavior: ../collect_samples.yaml
operator:
  - on: input /ask_count
    do: answer
    value: 20
  - on: entered /confirm
    after: 0.5
    do: force
    outcome: abort
  - do: force
    outcome: abort
    path: /report
    refused: not active
expect:
  outcome: cancelled
  outputs:
    payload: 0
  events:
    - requested /confirm proceed
    - feedback force accepted
    - exited /confirm abort
    - finished cancelled
