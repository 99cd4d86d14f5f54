# Substitutes: the operator's input is replaced by a state that answers 4 itself (by implementation:
# every Input state), and the confirmation by one that aborts after two seconds (by path).
format: 1
name: Collect Samples with its operator states substituted
run:
  behavior: ../collect_samples.yaml
substitutes:
  - implementation: Input
    outcome: received
    outputs:
      data: 9
  - path: /confirm
    outcome: abort
    after: 2
expect:
  outcome: cancelled
  events:
    - log /ask_count substitute for Input
    - exited /classify many
    - {event: exited, path: /confirm, outcome: abort, at: 2}
    - finished cancelled
