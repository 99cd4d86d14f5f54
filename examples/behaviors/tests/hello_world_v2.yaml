# Version 2 of Hello World, which hello_world_switch.test.yaml switches to while it runs: the same
# states, with another goodbye.
format: 1
name: Hello World
description: Greets the operator, waits a moment and says goodbye (version 2).
author: Tandem team
date: "2026-01-15"
tags: [example, tutorial]
parameters:
  - name: greeting
    type: text
    default: "Hello, operator!"
  - name: pause
    type: number
    default: 0.5
    min: 0
    max: 10
interface:
  outcomes: [finished]
root:
  container: state_machine
  initial: greet
  states:
    - name: greet
      implementation: Log
      parameters:
        text: !param greeting
      transitions: {done: wait}
    - name: wait
      implementation: Wait
      parameters:
        seconds: !param pause
      transitions: {done: goodbye}
    - name: goodbye
      implementation: Log
      parameters:
        text: See you soon.
      transitions: {done: finished}
