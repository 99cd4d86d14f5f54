# A ten-minute mission of three embedded behaviors: at full autonomy the robot handles every
# low-battery alert on the way alone; the operator only says how many samples to take. It runs on
# simulated time, in milliseconds.
format: 1
name: Inspect Site, a ten-minute mission
run:
  behavior: ../inspect_site.yaml
parameters:
  travel_time: 600
autonomy: full
time_limit: 700
operator:
  - on: input /sample/ask_count
    do: answer
    value: 2
expect:
  outcome: done
  outputs:
    payload: 0.5
  events:
    - 'log /greet/greet Starting the site inspection.'
    - {event: exited, path: /drive/drive_and_watch/drive, outcome: done, at: 600}
    - exited /drive arrived
    - {event: input, path: /sample/ask_count, data: {type: number}}
    - {event: finished, outcome: done, at: 600}
