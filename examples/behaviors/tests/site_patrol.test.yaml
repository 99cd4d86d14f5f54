# The mission of the paper's scenario on a quiet day: nothing collapses, nothing breaks, and at full
# autonomy the robot measures the four checkpoints alone. The sim plugin's states read their site
# from the environment (docs/sim.md); run it with the plugin on the search path:
#   TANDEM_PLUGIN_PATH=build/plugins build/bin/tandem test examples/behaviors/tests/site_patrol.test.yaml
format: 1
name: Site Patrol on a quiet day
run:
  behavior: ../site_patrol.yaml
autonomy: full
environment:
  TANDEM_SIM_SITE: {file: ../../sim/earthquake_site.yaml}
  TANDEM_SIM_TIMELINE: ""
time_limit: 600
expect:
  outcome: done
  outputs:
    shut_down: [compressor 3, boiler 4]
  events:
    - exited /cp1/read done
    - exited /cp2/read done
    - exited /cp3/read done
    - exited /cp4/read done
    - finished done
