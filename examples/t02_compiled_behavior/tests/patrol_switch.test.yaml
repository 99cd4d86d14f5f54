# The compiled Patrol without its robot: the drive is a substitute that takes 2 s. While the first
# survey runs locked, the operator switches to a new version of its document (patrol_v2.yaml): it
# runs interpreted, with the Survey state of the compiled behavior's manual section, and the locked
# survey carries on in it.
format: 1
name: Patrol, compiled, switched to its document during a locked survey
run:
  compiled: Patrol
parameters:
  checkpoints: 2
  survey_ticks: 10
substitutes:
  - path: /drive
    outcome: done
    after: 2
operator:
  - on: entered /survey
    do: lock
    path: /survey
  - do: switch
    file: patrol_v2.yaml
    parameters:                   # those of the running version: a running state keeps its own
      checkpoints: 2
      survey_ticks: 10
  - after: 0.5
    do: unlock
expect:
  outcome: done
  outputs:
    surveyed: 2
  events:
    - {event: log, path: /drive, message: "substitute for Wait, entered the 1st time", at: 0}
    - locked /survey
    - log /survey checkpoint 1 surveyed
    - {event: log, path: /drive, message: substitute for Wait, at: 2.9}   # the new version's drive
    - log /survey checkpoint 2 surveyed
    - 'log /report Patrol complete: 2 checkpoints surveyed.'
    - log /home Returning to the dock.
