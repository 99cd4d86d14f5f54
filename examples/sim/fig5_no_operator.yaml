# The same mission and events as fig5_operator.yaml with an operator who does nothing: at full
# autonomy the robot declares mission failure at CP 3 on its own, as the paper says it would.
format: 1
name: Fig. 5 without the operator
mission: ../behaviors/site_patrol.yaml
site: earthquake_site.yaml
timeline: fig5_timeline.yaml
autonomy: full
time_scale: 20
steps:
  - label: b
    event: Alternative path blocked, CP 3 is now unreachable
    robot: Declares mission failure on its own
    operator: Nothing (was not asked)
    when: {finished: failed}
expect:
  outcome: failed
  switches: 0
  checkpoints: {cp1: measured, cp2: measured, cp3: pending, cp4: pending}
