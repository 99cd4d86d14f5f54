# Drives while a second branch watches the battery. When the charge is low, a priority container
# pauses the drive (the other branch of the concurrency) until the operator decides.
format: 1
name: Watch Battery
description: Drives to the dock while watching the battery; a low battery pauses the drive until the operator decides.
author: Tandem team
date: "2026-01-15"
tags: [example, concurrency, priority]
parameters:
  - name: drive_seconds
    type: number
    label: Drive time
    hint: How long the drive takes, in seconds
    default: 2
    min: 0
    max: 600
  - name: low_battery
    type: number
    label: Low battery
    hint: Below this charge (percent) the robot asks the operator
    default: 20
    min: 0
    max: 100
interface:
  outcomes: [arrived, aborted]
  input_keys: [battery]
  output_keys: [battery]
userdata:
  battery: 100
root:
  container: state_machine
  initial: drive_and_watch
  states:
    - name: drive_and_watch
      container: concurrency
      outcomes: [arrived, aborted]
      input_keys: [battery]
      output_keys: [battery]
      transitions: {arrived: report, aborted: aborted}
      position: [40, 40]
      conditions:
        - outcome: arrived
          when: {drive: done}
        - outcome: aborted
          when: {watch: aborted}
      layout:
        notes:
          - text: |-
              The first condition that holds wins:
              arriving ends the watch as well.
            position: [40, 260]
            size: [260, 60]
      states:
        - name: drive
          implementation: Wait
          parameters:
            seconds: !param drive_seconds
          position: [40, 40]
        - name: watch
          container: state_machine
          outcomes: [aborted]
          input_keys: [battery]
          output_keys: [battery]
          position: [240, 40]
          initial: set_threshold
          states:
            - name: set_threshold
              implementation: SetUserdata
              parameters:
                value: !param low_battery
              transitions: {done: drain}
              remapping: {data: threshold}
            - name: drain
              implementation: Calculation
              parameters:
                expression: math.max(x - 10, 0)
              transitions: {done: check}
              remapping: {input_value: battery, output_value: battery}
            - name: check
              implementation: FlexibleCheckCondition
              parameters:
                predicate: battery < threshold
                input_keys: [battery, threshold]
              transitions: {"true": alert, "false": idle}
            - name: idle
              implementation: Wait
              parameters:
                seconds: 0.2
              transitions: {done: drain}
              rate: 20
            - name: alert
              container: priority
              outcomes: [resume, abort]
              input_keys: [battery]
              transitions: {resume: recharge, abort: aborted}
              autonomy: {abort: full}
              initial: warn
              states:
                - name: warn
                  implementation: LogKey
                  parameters:
                    text: "Battery low: {} %"
                    severity: warning
                  transitions: {done: ask}
                  remapping: {data: battery}
                - name: ask
                  implementation: OperatorDecision
                  parameters:
                    outcomes: [resume, abort]
                    hint: The battery is low. Go on driving?
                    suggestion: resume
                  transitions: {resume: resume, abort: abort}
                  autonomy: {resume: high}
            - name: recharge
              implementation: SetUserdata
              parameters:
                value: 100
              transitions: {done: idle}
              remapping: {data: battery}
    - name: report
      implementation: CheckCondition
      parameters:
        predicate: x > 0
      transitions: {"true": arrived, "false": aborted}
      remapping: {input_value: battery}
      position: [240, 40]
