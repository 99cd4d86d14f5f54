# An expected failure: an expression that fails at run time fails the behavior, naming the state.
format: 1
name: Calculation fails on a value it cannot compute with
run:
  state: Calculation
parameters:
  expression: x * 2
inputs:
  input_value: two
expect:
  status: failed
  failure: /Calculation
