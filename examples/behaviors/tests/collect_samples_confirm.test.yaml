# A large batch: the decision 'many' passes at autonomy high, but 'proceed' requires high and waits
# for the operator, who confirms it as soon as it is requested.
format: 1
name: Collect Samples confirms a large batch with the operator
run:
  behavior: ../collect_samples.yaml
autonomy: high
operator:
  - on: input /ask_count
    do: answer
    value: 8
  - on: requested /confirm proceed
    after: 1.5
    do: confirm
    outcome: proceed
expect:
  outcome: collected
  outputs:
    payload: 2.0
  events:
    - exited /classify many
    - {event: requested, path: /confirm, outcome: proceed, level: high}
    - {event: exited, path: /confirm, outcome: proceed, at: 1.5}
    - finished collected
