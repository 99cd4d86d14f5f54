# Fig. 5 without the operator, as the paper says it would go: at full autonomy nobody stops the
# robot from declaring the mission failed when CP 3 turns out unreachable.
format: 1
name: Site Patrol in Fig. 5 with nobody helping
run:
  behavior: ../site_patrol.yaml
autonomy: full
environment:
  TANDEM_SIM_SITE: {file: ../../sim/earthquake_site.yaml}
  TANDEM_SIM_TIMELINE: {file: ../../sim/fig5_timeline.yaml}
time_limit: 600
expect:
  outcome: failed
  events:
    - exited /cp3/go blocked
    - exited /cp3/go unreachable
    - finished failed
