# The compiled Patrol (build/lib/patrol.so, on the behavior path: tandem test --behavior-path), run
# like a document: its Survey state, written by hand in a manual section of patrol.cpp, surveys.
format: 1
name: Patrol, compiled, surveys three checkpoints
run:
  compiled: Patrol
parameters:
  checkpoints: 3
  survey_ticks: 4
expect:
  outcome: done
  outputs:
    surveyed: 3
  events:
    - log /survey checkpoint 1 surveyed in 4 ticks
    - log /survey checkpoint 3 surveyed
    - log /report Surveyed 3 checkpoints.
    - finished done
