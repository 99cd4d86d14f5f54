# At autonomy low, 'none' (which requires low) waits for the operator; raising the level lets the
# robot take it alone.
format: 1
name: Collect Samples at low autonomy waits until the level is raised
run:
  behavior: ../collect_samples.yaml
autonomy: low
operator:
  - on: input
    do: answer
    path: /ask_count
    value: 0
  - on: requested /classify none
    after: 2
    do: autonomy
    level: high
expect:
  outcome: cancelled
  outputs:
    payload: 0
  events:
    - requested /classify none
    - {event: autonomy, level: high, at: 2}
    - exited /classify none
    - finished cancelled
