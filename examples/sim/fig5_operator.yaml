# The operator of the paper's Fig. 5, for a headless run:
#   tandem demo --headless --operator examples/sim/fig5_operator.yaml
# Each step waits for what the robot does, then acts; the next step is armed once it is done.
# Where the operator's answer matters the robot waits for it (its autonomy makes it ask), and the
# one step where it does not (a) has tens of simulated seconds of slack before it would matter.
format: 1
name: Fig. 5 operator
mission: ../behaviors/site_patrol.yaml
site: earthquake_site.yaml
timeline: fig5_timeline.yaml
autonomy: full
time_scale: 20             # simulated seconds per real second on the robot
steps:
  - label: a
    event: Path to CP 3 blocked
    robot: Autonomously replans path
    operator: Precautiously reduces autonomy
    when: {transition: /cp3/go, outcome: blocked}
    do:
      - autonomy: high
  - label: b
    event: Alternative path blocked, CP 3 is now unreachable
    robot: Suggests mission failure due to unreachable CP 3
    operator: Abolishes CP 3, declines failure, mission continues
    when: {request: /cp3/go, outcome: unreachable}
    do:
      - lock: /cp3/go
      - switch: site_patrol_b1.yaml
      - unlock: /cp3/go
  - label: c
    event: Robot fails to lift arm due to on-site damage
    robot: Misses to detect failure, proposes success
    operator: Modifies behavior to account for the damaged arm
    when: {request: /cp4/lift, outcome: done}
    do:
      - lock: /cp4/lift
      - switch: site_patrol_b2.yaml
      - unlock: /cp4/lift
  - label: d
    event: Applied behavior modifications
    robot: Continues task autonomously
    operator: Nothing to do
    when: {finished: done}
expect:
  outcome: done
  switches: 2
  checkpoints: {cp1: measured, cp2: measured, cp3: skipped, cp4: measured}
