format: 1
name: Check Valve
description: Reads the valve lever in the far room.
author: Tandem tests
date: "2026-12-13"
interface:
  outcomes: [done, failed]
userdata:
  reading: 0
  shut_down: false
root:
  container: state_machine
  initial: go
  states:
    - name: go
      implementation: NavigateToCheckpoint
      parameters: {checkpoint: valve}
      transitions: {reached: lift, blocked: go, unreachable: failed}
      autonomy: {blocked: low, unreachable: full}
    - name: lift
      implementation: PositionArm
      parameters: {height: 0.9}
      transitions: {done: read, failed: failed}
    - name: read
      implementation: MeasureLever
      parameters: {checkpoint: valve}
      transitions: {done: report, failed: failed}
    - name: report
      implementation: ReportCheckpoint
      parameters: {checkpoint: valve, limit: 45}
      transitions: {reported: done}
