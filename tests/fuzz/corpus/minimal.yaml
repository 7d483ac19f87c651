world: {dt: 0.05, duration: 60, collision_radius: 1, target_radius: 15}
threats: [[0, 0, 10]]
target: [100, 0]
uavs: [[-50, 0], [-50, 10]]
