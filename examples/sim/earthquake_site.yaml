# The industrial site of the paper's Fig. 4, after an earthquake: walkways between machines, four
# checkpoints with a dial gauge or a valve lever each. Coordinates in metres (site frame, y up);
# a walkway's length is the distance between its ends unless it says otherwise. What goes wrong
# during a mission is a timeline: fig5_timeline.yaml is the paper's; this file has none of its own
# (a quiet day). The format is in docs/sim.md.
format: 1
name: earthquake site
nodes:
  start: [0, 0]
  a: [10, 0]
  cp1: [10, 8]
  b: [22, 0]
  cp2: [22, 10]
  c: [34, 0]
  d: [34, 14]
  cp3: [44, 22]
  e: [22, 22]
  cp4: [10, 22]
  f: [44, 8]
walkways:
  - {id: w1, from: start, to: a}
  - {id: w2, from: a, to: cp1}
  - {id: w3, from: a, to: b}
  - {id: w4, from: b, to: cp2}
  - {id: w5, from: b, to: c}
  - {id: w6, from: c, to: d}
  - {id: w7, from: d, to: cp3}
  - {id: w8, from: c, to: f}
  - {id: w9, from: f, to: cp3}
  - {id: w10, from: cp2, to: e}
  - {id: w11, from: e, to: cp4}
  - {id: w12, from: d, to: e}
  - {id: w13, from: cp1, to: cp4}
robot:
  start: start
  speed: 1.0                                  # m/s
  arm: {max: 1.8, speed: 0.25, height: 0.4}   # camera height reached with flippers retracted; stowed at 0.4 m
  flippers: {lift: 0.5, seconds: 3}           # deployed flippers raise the body by 0.5 m
  camera: {seconds: 2, tolerance: 0.05}
checkpoints:
  - {id: cp1, node: cp1, device: gauge, height: 0.8, reading: 4.2, scale: [0, 10], unit: bar, machine: pump 1}
  - {id: cp2, node: cp2, device: lever, height: 1.0, reading: 12, scale: [0, 90], unit: deg, machine: valve 2}
  - {id: cp3, node: cp3, device: gauge, height: 1.1, reading: 7.5, scale: [0, 10], unit: bar, machine: compressor 3}
  - {id: cp4, node: cp4, device: lever, height: 1.6, reading: 65, scale: [0, 90], unit: deg, machine: boiler 4}
