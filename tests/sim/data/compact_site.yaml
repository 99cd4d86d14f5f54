# The four checkpoints of the earthquake site close together, so that the Site Patrol mission runs
# to its end in well under a minute of simulated time (for tests that run every example).
format: 1
name: compact site
nodes:
  start: [0, 0]
  cp1: [2, 0]
  cp2: [2, 2]
  cp3: [0, 2]
  cp4: [-2, 2]
walkways:
  - {id: w1, from: start, to: cp1}
  - {id: w2, from: cp1, to: cp2}
  - {id: w3, from: cp2, to: cp3}
  - {id: w4, from: cp3, to: cp4}
robot:
  start: start
  speed: 2
  arm: {max: 1.8, speed: 0.5, height: 0.4}
checkpoints:
  - {id: cp1, node: cp1, device: gauge, height: 0.8, reading: 4.2, scale: [0, 10], unit: bar}
  - {id: cp2, node: cp2, device: lever, height: 1.0, reading: 12, unit: deg}
  - {id: cp3, node: cp3, device: gauge, height: 1.1, reading: 7.5, scale: [0, 10], unit: bar}
  - {id: cp4, node: cp4, device: lever, height: 1.6, reading: 65, unit: deg}
