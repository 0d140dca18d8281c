floors:
  0:
    id: 0
    uuid: 100
    name: A
    grid_map_origin: [0.0, 0.0]
    grid_map_resolution: [0.1, 0.1]
    grid_map_size: [20, 30]
    ground_z: 0.0
    room_map: room_maps/0.png
    cat_map: cat_maps/0.png
    up_stairs_id: 9
    up_stairs_portal: [17, 25]
    up_stairs_cost: 3.5
    down_stairs_id: -1
    down_stairs_portal: null
    down_stairs_cost: .inf
    rooms:
      1:
        id: 1
        uuid: 101
        name: kitchen
        location: [1.0, 0.75, 0.5]
        size: [2.0, 1.5, 1.0]
        connected_room_ids: [2]
        connected_room_uuids: [102]
        objects:
          1:
            id: 1
            uuid: 103
            name: table
            location: [0.6, 0.6, 0.4]
            size: [0.2, 0.2, 0.8]
            action_affordance: &aff
            - place on
            - sit at
            material: [wood, null]
      2:
        id: 2
        uuid: 102
        name: bedroom
        location: [1.0, 2.2, 0.5]
        connected_room_uuids: [101]
  1:
    id: 1
    uuid: 200
    name: B
    grid_map_origin: [0.0, 0.0]
    grid_map_resolution: [0.1, 0.1]
    grid_map_size: [20, 30]
    ground_z: 3.0
    room_map: room_maps/1.png
    cat_map: cat_maps/1.png
    up_stairs_portal: null
    up_stairs_cost: null
    down_stairs_id: 9
    down_stairs_portal: [17, 25]
    down_stairs_cost: 3.5
    rooms:
      3:
        id: 3
        uuid: 201
        name: office
        location: [1.0, 1.5, 3.5]
        connected_room_uuids: []
name: Synthetic
uuid: 1
