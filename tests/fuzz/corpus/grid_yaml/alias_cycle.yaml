name: Cycle
floors:
  0: &f
    id: 0
    rooms:
      1: *f
