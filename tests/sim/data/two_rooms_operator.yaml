# The operator on the second site: when the robot has replanned, it lowers the autonomy to low, so
# that the robot asks before it replans again; then it only watches.
format: 1
name: two rooms operator
mission: check_valve.yaml
site: two_rooms_site.yaml
autonomy: high
time_scale: 10
steps:
  - label: 1
    event: The direct walkway collapses
    robot: Replans round the corridor
    operator: Lowers the autonomy
    when: {log: "collapsed: the ceiling comes down"}
    do:
      - autonomy: low
  - label: 2
    event: The valve is read
    robot: Reports it
    operator: Nothing to do
    when: {finished: done}
expect:
  outcome: done
  switches: 0
  checkpoints: {valve: measured}
