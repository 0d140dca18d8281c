name: Bomb
uuid: 1
floors:
  0:
    id: 0
    uuid: 100
    grid_map_origin: [0.0, 0.0]
    grid_map_resolution: [0.1, 0.1]
    grid_map_size: [20, 30]
    ground_z: 0.0
    room_map: room_maps/0.png
    cat_map: cat_maps/0.png
    rooms:
      1: &r
        id: 1
        uuid: 101
        name: kitchen
        location: [1.0, 0.75, 0.5]
        objects:
          1: &o
            id: 1
            uuid: 103
            name: table
            location: [0.6, 0.6, 0.4]
            action_affordance:
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
            - sit at
          2: *o
          3: *o
          4: *o
          5: *o
          6: *o
          7: *o
          8: *o
          9: *o
          10: *o
          11: *o
          12: *o
          13: *o
          14: *o
          15: *o
          16: *o
          17: *o
          18: *o
          19: *o
          20: *o
          21: *o
          22: *o
          23: *o
          24: *o
          25: *o
          26: *o
          27: *o
          28: *o
          29: *o
          30: *o
          31: *o
          32: *o
          33: *o
          34: *o
          35: *o
          36: *o
          37: *o
          38: *o
          39: *o
          40: *o
          41: *o
          42: *o
          43: *o
          44: *o
          45: *o
          46: *o
          47: *o
          48: *o
          49: *o
          50: *o
          51: *o
          52: *o
          53: *o
          54: *o
          55: *o
          56: *o
          57: *o
          58: *o
          59: *o
          60: *o
          61: *o
          62: *o
          63: *o
          64: *o
          65: *o
          66: *o
          67: *o
          68: *o
          69: *o
          70: *o
          71: *o
          72: *o
          73: *o
          74: *o
          75: *o
          76: *o
          77: *o
          78: *o
          79: *o
          80: *o
          81: *o
          82: *o
          83: *o
          84: *o
          85: *o
          86: *o
          87: *o
          88: *o
          89: *o
          90: *o
          91: *o
          92: *o
          93: *o
          94: *o
          95: *o
          96: *o
          97: *o
          98: *o
          99: *o
          100: *o
          101: *o
          102: *o
          103: *o
          104: *o
          105: *o
          106: *o
          107: *o
          108: *o
          109: *o
          110: *o
          111: *o
          112: *o
          113: *o
          114: *o
          115: *o
          116: *o
          117: *o
          118: *o
          119: *o
          120: *o
          121: *o
          122: *o
          123: *o
          124: *o
          125: *o
          126: *o
          127: *o
          128: *o
          129: *o
          130: *o
          131: *o
          132: *o
          133: *o
          134: *o
          135: *o
          136: *o
          137: *o
          138: *o
          139: *o
          140: *o
          141: *o
          142: *o
          143: *o
          144: *o
          145: *o
          146: *o
          147: *o
          148: *o
          149: *o
          150: *o
      2: *r
      3: *r
      4: *r
      5: *r
      6: *r
      7: *r
      8: *r
      9: *r
      10: *r
      11: *r
      12: *r
      13: *r
      14: *r
      15: *r
      16: *r
      17: *r
      18: *r
      19: *r
      20: *r
      21: *r
      22: *r
      23: *r
      24: *r
      25: *r
      26: *r
      27: *r
      28: *r
      29: *r
      30: *r
      31: *r
      32: *r
      33: *r
      34: *r
      35: *r
      36: *r
      37: *r
      38: *r
      39: *r
      40: *r
      41: *r
      42: *r
      43: *r
      44: *r
      45: *r
      46: *r
      47: *r
      48: *r
      49: *r
      50: *r
      51: *r
      52: *r
      53: *r
      54: *r
      55: *r
      56: *r
      57: *r
      58: *r
      59: *r
      60: *r
      61: *r
      62: *r
      63: *r
      64: *r
      65: *r
      66: *r
      67: *r
      68: *r
      69: *r
      70: *r
      71: *r
      72: *r
      73: *r
      74: *r
      75: *r
      76: *r
      77: *r
      78: *r
      79: *r
      80: *r
      81: *r
      82: *r
      83: *r
      84: *r
      85: *r
      86: *r
      87: *r
      88: *r
      89: *r
      90: *r
      91: *r
      92: *r
      93: *r
      94: *r
      95: *r
      96: *r
      97: *r
      98: *r
      99: *r
      100: *r
      101: *r
      102: *r
      103: *r
      104: *r
      105: *r
      106: *r
      107: *r
      108: *r
      109: *r
      110: *r
      111: *r
      112: *r
      113: *r
      114: *r
      115: *r
      116: *r
      117: *r
      118: *r
      119: *r
      120: *r
      121: *r
      122: *r
      123: *r
      124: *r
      125: *r
      126: *r
      127: *r
      128: *r
      129: *r
      130: *r
      131: *r
      132: *r
      133: *r
      134: *r
      135: *r
      136: *r
      137: *r
      138: *r
      139: *r
      140: *r
      141: *r
      142: *r
      143: *r
      144: *r
      145: *r
      146: *r
      147: *r
      148: *r
      149: *r
      150: *r
