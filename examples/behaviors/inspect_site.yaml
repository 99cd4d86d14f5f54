# A mission made of other behaviors: each embedded behavior runs as one state, with its own
# parameter values and key remapping.
format: 1
name: Inspect Site
description: Greets the operator, drives to the inspection point watching the battery, then collects samples.
author: Tandem team
date: "2026-01-15"
tags: [example, embedded]
parameters:
  - name: travel_time
    type: number
    label: Travel time
    hint: Seconds the drive to the inspection point takes
    default: 1
    min: 0
    max: 600
interface:
  outcomes: [done, failed]
  output_keys: [payload]
userdata:
  charge: 80
  payload: 0
root:
  container: state_machine
  initial: greet
  states:
    - name: greet
      behavior: Hello World
      parameters:
        greeting: Starting the site inspection.
        pause: 0
      transitions: {finished: drive}
      position: [40, 40]
    - name: drive
      behavior: Watch Battery
      parameters:
        drive_seconds: !param travel_time
      transitions: {arrived: sample, aborted: failed}
      autonomy: {aborted: high}
      remapping: {battery: charge}
      position: [220, 40]
    - name: sample
      behavior: Collect Samples
      transitions: {collected: done, cancelled: failed}
      position: [400, 40]
