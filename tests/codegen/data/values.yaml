# Values whose C++ literals are easy to get wrong: the test compiles this behavior and compares its
# parameters and defaults, JSON type and all, with the interpreted ones.
format: 1
name: Values
description: "Every kind of value: quotes \" and backslashes \\, tabs\tand\nnewlines, UTF-8 (Grüße, 日本), numbers."
interface:
  outcomes: [done]
userdata:
  text: "say \"hi\" \\ then\ttab\r\n end"
  control: "\x01\x7f bell \a"
  utf8: "Grüße, 日本, 🤖"
  zero: 0
  negative: -42
  big: 9223372036854775807
  small: -9223372036854775808
  huge: 18446744073709551615
  tenth: 0.1
  tiny: 5.0e-324
  large: 1.7976931348623157e+308
  minus_zero: -0.0
  whole: 2.0
  infinite: .inf
  "yes": true
  nothing: null
  list: [1, "two", 3.5, [4, [5]], {six: 6}]
  empty_list: []
  empty_map: {}
  nested: {a: {b: [true, false, null]}, "quote\"key": "v"}
root:
  container: state_machine
  initial: set
  states:
    - name: set
      implementation: SetUserdata
      parameters:
        value: {kinds: [0, -1, 2.5, "x\\y", "tab\there"], deep: {deeper: [[], {}]}}
      transitions: {done: log}
      remapping: {data: list}
    - name: log
      implementation: Log
      parameters:
        text: "line one\nline \"two\" \\ end ?? ??= \u0000 nul"
      transitions: {done: done}
