# The smallest behavior test: run a document with its defaults and check how it ends.
format: 1
name: Hello World greets, waits and says goodbye
run:
  behavior: ../hello_world.yaml
expect:
  outcome: finished
  events:
    - log /greet Hello, operator!
    - entered /wait
    - exited /wait done
    - log /goodbye Goodbye.
    - finished finished
