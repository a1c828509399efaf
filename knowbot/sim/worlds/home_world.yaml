# The home world: a flat on home.yaml (drawn by tools/make_worlds.py). A hall runs north-south in the
# middle (x 6.15-8.2); west of it the living room (south) and the kitchen (north), joined by a door; east
# of it the bedroom (south) and the bathroom (north). Map frame in metres, x east, y north.
# Objects: pose [x, y], theta_deg = the object's front (outward normal), size [W, H, D]; comments name
# the room each object stands in.
map: home.yaml
rooms:
  - {label: hall, concept: Hall, at: [7.2, 6]}
  - {label: living_room, concept: LivingRoom, at: [2.5, 5.2]}
  - {label: kitchen, concept: Kitchen, at: [4.8, 7.4]}
  - {label: bedroom, concept: Bedroom, at: [10.5, 4.2]}
  - {label: bathroom, concept: Bathroom, at: [11, 9]}
doors:  # theta = direction of passage
  - {label: door1, concept: Door, at: [6.1, 4.2], theta_deg: 0, width: 1}
  - {label: door2, concept: Door, at: [6.1, 8.6], theta_deg: 0, width: 1}
  - {label: door3, concept: Door, at: [3, 6.3], theta_deg: 90, width: 0.9}
  - {label: door4, concept: Door, at: [8.3, 4], theta_deg: 0, width: 1}
  - {label: door5, concept: Door, at: [8.3, 8.6], theta_deg: 0, width: 0.9}
objects:
  # kitchen
  - {label: fridge1, concept: Fridge, pose: [1.6, 10.4], theta_deg: -90, size: [0.7, 1.8, 0.7], colour: white}
  - {label: oven1, concept: Oven, pose: [2.8, 10.45], theta_deg: -90, size: [0.6, 0.9, 0.6], colour: black}
  - {label: sink1, concept: Sink, pose: [4, 10.5], theta_deg: -90, size: [0.6, 0.9, 0.5], colour: white}
  - {label: microwave1, concept: Microwave, pose: [5, 10.55], theta_deg: -90, size: [0.5, 0.3, 0.4], colour: grey}
  - {label: socket1, concept: Socket, pose: [5.95, 10], theta_deg: 180, size: [0.1, 0.1, 0.05], colour: white}
  - {label: table1, concept: Table, pose: [3.6, 8.2], theta_deg: 0, size: [1.2, 0.75, 0.8], colour: brown}
  - {label: chair1, concept: Chair, pose: [2.9, 8.2], theta_deg: 0, size: [0.45, 0.9, 0.45], colour: brown}
  - {label: chair2, concept: Chair, pose: [4.3, 8.2], theta_deg: 180, size: [0.45, 0.9, 0.45], colour: brown}
  - {label: recycle_bin1, concept: RecycleBin, pose: [5.7, 6.7], theta_deg: 90, size: [0.4, 0.6, 0.4], colour: green}
  # living_room
  - {label: television1, concept: Television, pose: [1.4, 3.6], theta_deg: 0, size: [1.2, 0.7, 0.3], colour: black}
  - {label: sofa1, concept: Sofa, pose: [4.5, 3.6], theta_deg: 180, size: [2, 0.8, 0.9], colour: blue}
  - {label: table2, concept: Table, pose: [3, 3.6], theta_deg: 0, size: [1, 0.45, 0.6], colour: brown}
  - {label: lamp1, concept: Lamp, pose: [1.5, 1.5], theta_deg: 45, size: [0.4, 1.6, 0.4], colour: yellow}
  - {label: bookshelf1, concept: Bookshelf, pose: [3.6, 1.4], theta_deg: 90, size: [1.2, 2, 0.35], colour: brown}
  - {label: plant1, concept: Plant, pose: [5.6, 1.6], theta_deg: 135, size: [0.5, 1.2, 0.5], colour: green}
  - {label: socket2, concept: Socket, pose: [1.25, 2.8], theta_deg: 0, size: [0.1, 0.1, 0.05], colour: white}
  # bedroom
  - {label: bed1, concept: Bed, pose: [12.75, 3.9], theta_deg: 180, size: [1.6, 0.5, 2], colour: white}
  - {label: wardrobe1, concept: Wardrobe, pose: [10, 1.55], theta_deg: 90, size: [1.6, 2, 0.6], colour: brown}
  - {label: lamp2, concept: Lamp, pose: [13.55, 5], theta_deg: 180, size: [0.4, 0.6, 0.4], colour: white}
  - {label: chair3, concept: Chair, pose: [9, 5.8], theta_deg: 0, size: [0.45, 0.9, 0.45], colour: red}
  - {label: socket3, concept: Socket, pose: [13.75, 5.5], theta_deg: 180, size: [0.1, 0.1, 0.05], colour: white}
  # bathroom
  - {label: toilet1, concept: Toilet, pose: [13.35, 9.8], theta_deg: 180, size: [0.4, 0.8, 0.7], colour: white}
  - {label: sink2, concept: Sink, pose: [11, 10.5], theta_deg: -90, size: [0.6, 0.9, 0.5], colour: white}
  - {label: bathtub1, concept: Bathtub, pose: [10.6, 7.4], theta_deg: 90, size: [1.7, 0.6, 0.75], colour: white}
  # hall
  - {label: plant2, concept: Plant, pose: [7.2, 10.5], theta_deg: -90, size: [0.5, 1.2, 0.5], colour: green}
people:
  - {label: mario, concept: Person, at: [2.6, 5]}  # living_room
  - {label: lucia, concept: Person, at: [2.2, 7.2]}  # kitchen
  - {label: nonna, concept: Person, at: [10.5, 5.2]}  # bedroom
robot: {pose: [7.2, 2], theta_deg: 90}
