# Asks the operator how many samples to take, decides how to go on, and computes the payload.
# Uses Input, Decision, OperatorDecision, Calculation, FlexibleCalculation, SetUserdata, LogKey
# and a nested state machine.
format: 1
name: Collect Samples
description: Asks how many samples to take, confirms large batches with the operator and reports the payload.
author: Tandem team
date: "2026-01-15"
tags: [example, operator]
parameters:
  - name: sample_weight
    type: number
    label: Sample weight
    hint: Kilograms per sample
    default: 0.25
    min: 0.01
    max: 5
  - name: max_samples
    type: integer
    label: Largest batch
    hint: Batches above this many samples need the operator's confirmation
    default: 5
    min: 1
    max: 100
interface:
  outcomes: [collected, cancelled]
  output_keys: [payload]
userdata:
  count: 0
  payload: 0
root:
  container: state_machine
  initial: ask_count
  states:
    - name: ask_count
      implementation: Input
      parameters:
        type: number
        prompt: How many samples should the robot take?
      transitions: {received: set_limit, aborted: cancelled}
      autonomy: {aborted: full}
      remapping: {data: count}
      position: [40, 40]
    - name: set_limit
      implementation: SetUserdata
      parameters:
        value: !param max_samples
      transitions: {done: classify}
      remapping: {data: limit}
      position: [40, 200]
    - name: classify
      implementation: Decision
      parameters:
        outcomes: [none, some, many]
        expression: "x == 0 and 'none' or (x <= 5 and 'some' or 'many')"
      transitions: {none: cancelled, some: compute, many: confirm}
      autonomy: {none: low, many: low}
      remapping: {input_value: count}
      position: [220, 40]
    - name: confirm
      implementation: OperatorDecision
      parameters:
        outcomes: [proceed, abort]
        hint: A large batch takes long. Go ahead?
        suggestion: proceed
      transitions: {proceed: compute, abort: cancelled}
      autonomy: {proceed: high, abort: off}
      position: [400, 120]
    - name: compute
      container: state_machine
      outcomes: [done]
      input_keys: [count]
      output_keys: [payload]
      userdata:
        weight: 0.25
      transitions: {done: report}
      position: [400, 40]
      initial: set_weight
      states:
        - name: set_weight
          implementation: SetUserdata
          parameters:
            value: !param sample_weight
          transitions: {done: doubled}
          remapping: {data: weight}
        - name: doubled
          implementation: Calculation
          parameters:
            expression: x * 2
          transitions: {done: weigh}
          remapping: {input_value: count, output_value: tries}
        - name: weigh
          implementation: FlexibleCalculation
          parameters:
            expression: count * weight
            input_keys: [count, weight]
          transitions: {done: done}
          remapping: {output_value: payload}
    - name: report
      implementation: LogKey
      parameters:
        text: "Payload: {} kg"
      transitions: {done: collected}
      remapping: {data: payload}
      position: [580, 40]
