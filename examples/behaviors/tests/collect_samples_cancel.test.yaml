# An empty answer cancels the input; 'aborted' requires full autonomy, so the robot never takes it
# alone: the operator confirms it. Confirming before anything is requested is refused.
format: 1
name: Collect Samples cancelled by the operator
run:
  behavior: ../collect_samples.yaml
autonomy: full
operator:
  - do: confirm
    refused: no outcome request
  - on: input /ask_count
    do: answer
    value: ~
  - on: requested /ask_count aborted
    do: confirm
expect:
  outcome: cancelled
  events:
    - requested /ask_count aborted
    - exited /ask_count aborted
    - finished cancelled
