# Patrol B', to switch to in patrol_switch.test.yaml: a new report, and a last state that reads a key
# new in this version (its default applies after the switch). The survey is unchanged.
format: 1
name: Patrol
description: Drives to each checkpoint of the site and surveys it, reports, and returns to base.
author: Tandem team
date: "2026-01-21"
tags: [example, tutorial, compiled]
parameters:
  - name: checkpoints
    type: integer
    label: Checkpoints
    hint: How many checkpoints the patrol surveys
    default: 2
    min: 1
    max: 20
  - name: survey_ticks
    type: integer
    label: Survey length
    hint: Ticks a survey takes at one checkpoint
    default: 5
    min: 1
    max: 1000
interface:
  outcomes: [done]
  output_keys: [surveyed]
userdata:
  surveyed: 0
  base: the dock
root:
  container: state_machine
  initial: start
  states:
    - name: start
      implementation: Log
      parameters:
        text: The patrol starts.
      transitions: {done: drive}
      position: [40, 40]
    - name: drive
      implementation: Wait
      parameters:
        seconds: 0.5
      transitions: {done: survey}
      position: [200, 40]
    - name: survey
      implementation: Survey
      parameters:
        ticks: !param survey_ticks
        checkpoints: !param checkpoints
      transitions: {next: drive, complete: report}
      remapping: {count: surveyed}
      position: [360, 40]
    - name: report
      implementation: LogKey
      parameters:
        text: "Patrol complete: {} checkpoints surveyed."
      transitions: {done: home}
      remapping: {data: surveyed}
      position: [520, 40]
    - name: home
      implementation: LogKey
      parameters:
        text: "Returning to {}."
      transitions: {done: done}
      remapping: {data: base}
      position: [680, 40]
