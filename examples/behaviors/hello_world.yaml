# The smallest useful behavior: a state machine of three generic states.
format: 1
name: Hello World
description: Greets the operator, waits a moment and says goodbye.
author: Tandem team
date: "2026-01-15"
tags: [example, tutorial]
parameters:
  - name: greeting
    type: text
    label: Greeting
    hint: What the robot says first
    default: "Hello, operator!"
  - name: pause
    type: number
    label: Pause
    hint: Seconds between the greeting and the goodbye
    default: 0.5
    min: 0
    max: 10
  - name: tone
    type: enum
    label: Tone
    hint: How the station shows the messages
    default: info
    options: [info, warning]
interface:
  outcomes: [finished]
root:
  container: state_machine
  initial: greet
  layout:
    outcomes:
      finished: [520, 60]
    notes:
      - text: Every outcome here is taken by the robot alone.
        position: [40, 160]
  states:
    - name: greet
      implementation: Log
      parameters:
        text: !param greeting
        severity: !param tone
      transitions: {done: wait}
      position: [40, 40]
    - name: wait
      implementation: Wait
      parameters:
        seconds: !param pause
      transitions: {done: goodbye}
      position: [200, 40]
    - name: goodbye
      implementation: Log
      parameters:
        text: Goodbye.
      transitions: {done: finished}
      position: [360, 40]
