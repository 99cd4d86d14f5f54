# The drive fails: a substitute returns 'aborted' the first time and 'arrived' the second. 'aborted'
# requires autonomy high, so at high it waits; the operator repeats the drive instead of accepting
# it, and the second attempt arrives. The mission then waits for the operator's input, which never
# comes: the test stops there and expects the behavior still running.
format: 1
name: Inspect Site repeats a failed drive
run:
  behavior: ../inspect_site.yaml
time_limit: 60
substitutes:
  - path: /drive
    returns:
      - outcome: aborted
        after: 5
      - outcome: arrived
        after: 10
operator:
  - on: requested /drive aborted
    after: 1
    do: repeat
    path: /drive
expect:
  status: running
  events:
    - {event: requested, path: /drive, outcome: aborted, at: 5}
    - 'log /drive substitute for container /drive, entered the 2nd time'
    - {event: exited, path: /drive, outcome: arrived, at: 16}
    - input /sample/ask_count
