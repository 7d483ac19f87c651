world: {dt: 1, dt: 2, duration: 1, collision_radius: 0, target_radius: 1}
threats: []
target: [0, 0]
uavs: [[1, 1]]
