# A second, small site for the tests: two rooms and a corridor round them; a valve lever in the far
# room. The timeline collapses the direct walkway under the robot 3 s into the mission.
format: 1
name: two rooms
nodes:
  door: [0, 0]
  far: [10, 0]
  corridor: [5, 6]
walkways:
  - {id: direct, from: door, to: far}
  - {id: round1, from: door, to: corridor}
  - {id: round2, from: corridor, to: far}
robot:
  start: door
  speed: 2
  arm: {max: 1.2, speed: 0.5, height: 0.3}
checkpoints:
  - {id: valve, node: far, device: lever, height: 0.9, reading: 30, unit: deg, machine: the heating}
timeline:
  - {at: 3, collapse: direct, note: the ceiling comes down}
