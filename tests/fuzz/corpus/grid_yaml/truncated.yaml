floors:
  0:
    id: 0
    grid_map_size: [20, 30]
    room_map: room_maps/0.png
