# What goes wrong in the paper's Fig. 5, on earthquake_site.yaml. Each event happens when the robot
# first reaches a node (or 'at' a time in seconds since the mission started).
format: 1
name: Fig. 5
timeline:
  # a: the planned path to CP 3 (e, d, cp3) gets blocked as the robot reaches e: it replans via d, c, f.
  - {reached: e, collapse: w7, note: debris falls onto the walkway from d to CP 3}
  # b: the alternative path is blocked too as the robot reaches f: CP 3 is unreachable.
  - {reached: f, collapse: w9, note: the walkway from f to CP 3 gives way}
  # c: at CP 4 falling parts hit the sensor arm: it cannot lift the camera above 1.2 m any more.
  - {reached: cp4, damage_arm: 1.2, note: falling parts hit the sensor arm}
