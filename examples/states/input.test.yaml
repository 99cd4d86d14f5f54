# An input request answered by the scripted operator; numbers in the output compared within a
# tolerance.
format: 1
name: Input normalises a point
run:
  state: Input
parameters:
  type: point2d
  prompt: Where is the sample?
operator:
  - on: {event: input, data: {type: point2d, prompt: Where is the sample?}}
    do: answer
    value: [1.5, -2.0000001]
expect:
  outcome: received
  outputs:
    data: {x: 1.5, y: -2}
  tolerance: 0.001
