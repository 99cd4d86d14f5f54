# Autonomy levels on the outcomes of the state under test, like 'autonomy:' on a state of a
# document: 'far' requires high, so at high it waits for the operator, who confirms it.
format: 1
name: Decision waits for the operator on a guarded outcome
run:
  state: Decision
  autonomy: {far: high}
parameters:
  outcomes: [near, far]
  expression: "x > 10 and 'far' or 'near'"
inputs:
  input_value: 25
autonomy: high
operator:
  - on: requested /Decision far
    after: 0.5
    do: confirm
    outcome: far
expect:
  outcome: far
  events:
    - {event: requested, path: /Decision, outcome: far, level: high}
    - feedback confirm accepted
    - {event: finished, outcome: far, at: 0.5}
