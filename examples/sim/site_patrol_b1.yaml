# B' of the paper's Fig. 5 b: the operator abolishes CP 3, which no walkway reaches any more. Switched
# to while /cp3/go is locked: its every outcome now reports CP 3 as skipped and the mission goes on.
format: 1
name: Site Patrol
description: Patrols the four checkpoints of the earthquake site, measures each and decides which machines to shut down.
author: Tandem team
date: "2026-12-13"
tags: [example, sim, fig5]
interface:
  outcomes: [done, failed]
  output_keys: [shut_down]
userdata:
  shut_down: []
root:
  container: state_machine
  initial: cp1
  states:
    - name: cp1
      container: state_machine
      outcomes: [done, failed]
      userdata: {reading: 0, shut_down: false}
      transitions: {done: cp2, failed: failed}
      position: [40, 40]
      initial: go
      states:
        - name: go
          implementation: NavigateToCheckpoint
          parameters: {checkpoint: cp1}
          transitions: {reached: lift, blocked: go, unreachable: failed}
          autonomy: {reached: off, blocked: low, unreachable: high}
          position: [40, 40]
        - name: lift
          implementation: PositionArm
          parameters: {height: 0.8}
          transitions: {done: read, failed: failed}
          autonomy: {done: high, failed: high}
          position: [220, 40]
        - name: read
          implementation: MeasureGauge
          parameters: {checkpoint: cp1}
          transitions: {done: report, failed: failed}
          autonomy: {failed: high}
          position: [400, 40]
        - name: report
          implementation: ReportCheckpoint
          parameters: {checkpoint: cp1, limit: 6}
          transitions: {reported: stow}
          position: [580, 40]
        - name: stow
          implementation: PositionArm
          parameters: {height: 0.4}
          transitions: {done: done, failed: done}
          position: [760, 40]
    - name: cp2
      container: state_machine
      outcomes: [done, failed]
      userdata: {reading: 0, shut_down: false}
      transitions: {done: cp3, failed: failed}
      position: [220, 40]
      initial: go
      states:
        - name: go
          implementation: NavigateToCheckpoint
          parameters: {checkpoint: cp2}
          transitions: {reached: lift, blocked: go, unreachable: failed}
          autonomy: {reached: off, blocked: low, unreachable: high}
          position: [40, 40]
        - name: lift
          implementation: PositionArm
          parameters: {height: 1.0}
          transitions: {done: read, failed: failed}
          autonomy: {done: high, failed: high}
          position: [220, 40]
        - name: read
          implementation: MeasureLever
          parameters: {checkpoint: cp2}
          transitions: {done: report, failed: failed}
          autonomy: {failed: high}
          position: [400, 40]
        - name: report
          implementation: ReportCheckpoint
          parameters: {checkpoint: cp2, limit: 45}
          transitions: {reported: stow}
          position: [580, 40]
        - name: stow
          implementation: PositionArm
          parameters: {height: 0.4}
          transitions: {done: done, failed: done}
          position: [760, 40]
    - name: cp3
      container: state_machine
      outcomes: [done]
      userdata: {reading: 0, shut_down: false}
      transitions: {done: cp4}
      position: [400, 40]
      initial: go
      states:
        - name: go
          implementation: NavigateToCheckpoint
          parameters: {checkpoint: cp3}
          transitions: {reached: skip, blocked: skip, unreachable: skip}
          position: [40, 40]
        - name: skip
          implementation: SkipCheckpoint
          parameters: {checkpoint: cp3, reason: "abolished by the operator: no walkway leads there"}
          transitions: {done: done}
          position: [220, 40]
    - name: cp4
      container: state_machine
      outcomes: [done, failed]
      userdata: {reading: 0, shut_down: false}
      transitions: {done: report, failed: failed}
      position: [580, 40]
      initial: go
      states:
        - name: go
          implementation: NavigateToCheckpoint
          parameters: {checkpoint: cp4}
          transitions: {reached: lift, blocked: go, unreachable: failed}
          autonomy: {reached: off, blocked: low, unreachable: high}
          position: [40, 40]
        - name: lift
          implementation: PositionArm
          parameters: {height: 1.6}
          transitions: {done: read, failed: failed}
          autonomy: {done: high, failed: high}
          position: [220, 40]
        - name: read
          implementation: MeasureLever
          parameters: {checkpoint: cp4}
          transitions: {done: report, failed: failed}
          autonomy: {failed: high}
          position: [400, 40]
        - name: report
          implementation: ReportCheckpoint
          parameters: {checkpoint: cp4, limit: 45}
          transitions: {reported: stow}
          position: [580, 40]
        - name: stow
          implementation: PositionArm
          parameters: {height: 0.4}
          transitions: {done: done, failed: done}
          position: [760, 40]
    - name: report
      implementation: ReportMission
      transitions: {done: done}
      position: [760, 200]
