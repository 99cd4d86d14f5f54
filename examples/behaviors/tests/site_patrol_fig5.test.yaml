# The paper's Fig. 5 on simulated time: the walkways to CP 3 collapse, the sensor arm gets damaged
# at CP 4, and the operator adapts the running behavior twice (examples/sim/site_patrol_b1.yaml
# drops CP 3, site_patrol_b2.yaml deploys the flippers before lifting the arm), so that CP 1, 2 and
# 4 are measured truly in one run. tandem demo --headless plays the same over the real link.
format: 1
name: Site Patrol with the operator of Fig. 5
run:
  behavior: ../site_patrol.yaml
autonomy: full
environment:
  TANDEM_SIM_SITE: {file: ../../sim/earthquake_site.yaml}
  TANDEM_SIM_TIMELINE: {file: ../../sim/fig5_timeline.yaml}
time_limit: 600
operator:
  # a: the path to CP 3 is blocked; the robot replans alone; the operator lowers the autonomy.
  - on: exited /cp3/go blocked
    do: autonomy
    level: high
  # b: CP 3 is unreachable; the robot's suggestion of failure waits; the operator removes CP 3.
  - on: requested /cp3/go unreachable
    do: lock
    path: /cp3/go
  - do: switch
    file: ../../sim/site_patrol_b1.yaml
  - do: unlock
  # c: the damaged arm says it reached the height; the operator adds the flippers before it.
  - on: requested /cp4/lift done
    do: lock
    path: /cp4/lift
  - do: switch
    file: ../../sim/site_patrol_b2.yaml
  - do: unlock
expect:
  outcome: done
  outputs:
    shut_down: [boiler 4]
  events:
    - exited /cp3/go blocked
    - autonomy high
    - requested /cp3/go unreachable
    - {event: telemetry, message: sim/robot, data: {arm: {damaged: true}}}
    - requested /cp4/lift done
    - exited /cp4/read done
    - finished done
