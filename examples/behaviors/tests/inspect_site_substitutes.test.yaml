# Substitutes for whole embedded behaviors and for an implementation: the drive (an embedded Watch
# Battery, by path) arrives after 30 s and reports the charge it arrived with, and every Input
# answers 4 itself, so no operator is needed.
format: 1
name: Inspect Site with the drive and the operator's input substituted
run:
  behavior: ../inspect_site.yaml
substitutes:
  - path: /drive
    outcome: arrived
    after: 30
    outputs:
      battery: 55
  - implementation: Input
    outcome: received
    outputs:
      data: 4
expect:
  outcome: done
  outputs:
    payload: 1.0
  events:
    - {event: log, path: /drive, message: 'inputs {"battery":80}'}
    - {event: exited, path: /drive, outcome: arrived, at: 30}
    - exited /sample/ask_count received
    - finished done
