{vehicle_file: config/vehicle.yaml, world_file: config/worlds/pillars.yaml, lockstep: false}
