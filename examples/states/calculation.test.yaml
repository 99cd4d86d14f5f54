# Input userdata in, output userdata out.
format: 1
name: Calculation doubles its input
run:
  state: Calculation
parameters:
  expression: x * 2
inputs:
  input_value: 21
expect:
  outcome: done
  outputs:
    output_value: 42
