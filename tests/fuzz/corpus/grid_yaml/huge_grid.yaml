floors:
  0:
    id: 0
    uuid: 100
    grid_map_origin: [0.0, 0.0]
    grid_map_resolution: [0.1, 0.1]
    grid_map_size: [100000000, 100000000]
    room_map: room_maps/0.png
    cat_map: cat_maps/0.png
    rooms: {}
