# A scripted operator answers the input request; the robot decides the rest alone at autonomy high.
format: 1
name: Collect Samples takes three samples
run:
  behavior: ../collect_samples.yaml
autonomy: high
operator:
  - on: input /ask_count
    do: answer
    value: 3
expect:
  outcome: collected
  outputs:
    payload: 0.75
  events:
    - {event: input, path: /ask_count, data: {type: number, attempt: 1}}
    - exited /classify some
    - 'log /report Payload: 0.75 kg'
