# Bad input fixture: scenarios/paper2012.yaml with ONE defect: planner.replan is 'sometimes', not true or false.
# Checked by tests/integration/test_bad_input.cpp.
name: paper2012
clock: lockstep
world:
  dt: 0.05              # [s]
  duration: 60.0        # [s] time limit
  collision_radius: 1.0 # [m]
  target_radius: 15.0   # [m]
threats:                # [x, y, radius] in m
  - [-50, -80, 15]      # T1
  - [-75, -10, 10]      # T2
  - [-60,  50, 15]      # T3
  - [-25, -40, 10]      # T4
  - [-30,  20, 10]      # T5
  - [ -5,  60, 15]      # T6
  - [ 25, -70, 10]      # T7
  - [ 25,   0, 10]      # T8
  - [ 60, -40, 15]      # T9
  - [ 50,  50, 15]      # T10
target: [90, 10]
uavs:                   # [x, y] in m, UAV id = index + 1
  - [-50, -80]          # U1
  - [-93, -80]          # U2
  - [-70, -75]          # U3
  - [-95, -95]          # U4
  - [-82, -90]          # U5
  - [-84, -75]          # U6
  - [-90, -65]          # U7
  - [-78, -70]          # U8
  - [-90, -90]          # U9
  - [-77, -80]          # U10
planner:
  k: 0.5                # weight of the threat cost (eq. 6); the paper gives none: chosen from the k sweep
                        # (docs/method.md): the paper's cost keeps out of every disc for k >= 0.043
  cost: safe            # safe (default): the paper's cost under the clearance constraint; paper: eq. 3-6 only
  clearance: 10.0       # [m] safe mode: no route edge inside a threat disc grown by this
  replan: sometimes     # must be true or false
behavior:
  d: 12.0               # [m] desired neighbour distance
  r: 15.0               # [m] sense radius: 1.25 d, so the mean covers the first ring of neighbours
  l: 10.0               # [m] safety margin beyond each threat radius
  v: 15.0               # [m/s] migration speed
  max_speed: 20.0       # [m/s]
  max_accel: 10.0       # [m/s^2]
  path_radius: 12.0     # [m] about the half-width of the swarm
  weights:
    neighbour: 4.0
    threat: 1.0
    migration: 1.0
    path: 0.5
