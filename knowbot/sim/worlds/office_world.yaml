# The office world: a university department floor like Sapienza DIAG's (thesis ch. 3), on office.yaml
# (drawn by tools/make_worlds.py). A 2 m corridor runs west-east (y 7.55-9.6) with offices, two laboratories,
# a meeting room, a storage room (south side), a kitchenette and a restroom (north side); at its east end
# the emergency exit opens onto a small stairwell; a closed pipe shaft separates the restroom from office6.
# Map frame in metres, x east, y north.
# Objects: pose [x, y], theta_deg = the object's front (outward normal, usually away from the wall it
# stands against), size [W, H, D]. Comments name the room each object stands in.
map: office.yaml
rooms:
  - {label: corridor, concept: Corridor, at: [20, 8.6]}
  - {label: stairwell, concept: Stairwell, at: [43, 7]}
  - {label: office1, concept: Office, at: [3.6, 5.5]}
  - {label: office2, concept: Office, at: [8.6, 4.3]}
  - {label: lab1, concept: Laboratory, at: [15.1, 4.3]}
  - {label: meeting_room, concept: MeetingRoom, at: [22.6, 5.8]}
  - {label: office3, concept: Office, at: [28.6, 4.3]}
  - {label: lab2, concept: Laboratory, at: [34.6, 4.3]}
  - {label: storage, concept: StorageRoom, at: [40.1, 4.3]}
  - {label: office4, concept: Office, at: [3.6, 12.9]}
  - {label: office5, concept: Office, at: [8.6, 12.9]}
  - {label: kitchenette, concept: Kitchenette, at: [13.6, 14]}
  - {label: restroom, concept: Restroom, at: [17.6, 12.9]}
  - {label: office6, concept: Office, at: [21.6, 12.9]}
  - {label: office7, concept: Office, at: [26.6, 12.9]}
  - {label: office8, concept: Office, at: [32.1, 12.9]}
  - {label: office9, concept: Office, at: [40, 12]}
doors:  # theta = direction of passage; the corridor doors pass north-south (90 deg)
  - {label: door1, concept: Door, at: [5, 7.5], theta_deg: 90, width: 1}
  - {label: door2, concept: Door, at: [10, 7.5], theta_deg: 90, width: 1}
  - {label: door3, concept: Door, at: [12.6, 7.5], theta_deg: 90, width: 1.2}
  - {label: door4, concept: Door, at: [22.6, 7.5], theta_deg: 90, width: 1.2}
  - {label: door5, concept: Door, at: [30, 7.5], theta_deg: 90, width: 1}
  - {label: door6, concept: Door, at: [32.6, 7.5], theta_deg: 90, width: 1.2}
  - {label: door7, concept: Door, at: [39.2, 7.5], theta_deg: 90, width: 0.9}
  - {label: door8, concept: Door, at: [5, 9.7], theta_deg: 90, width: 1}
  - {label: door9, concept: Door, at: [10, 9.7], theta_deg: 90, width: 1}
  - {label: door10, concept: Door, at: [12.6, 9.7], theta_deg: 90, width: 1}
  - {label: door11, concept: Door, at: [17.6, 9.7], theta_deg: 90, width: 0.9}
  - {label: door12, concept: Door, at: [20.2, 9.7], theta_deg: 90, width: 1}
  - {label: door13, concept: Door, at: [25.2, 9.7], theta_deg: 90, width: 1}
  - {label: door14, concept: Door, at: [30.2, 9.7], theta_deg: 90, width: 1}
  - {label: door15, concept: Door, at: [36.4, 9.7], theta_deg: 90, width: 1}
  - {label: emergency_door1, concept: EmergencyDoor, at: [42.1, 8.6], theta_deg: 0, width: 1.2}
  # windows: structural elements in the outer walls; theta = through the window, into the room
  - {label: window1, concept: Window, at: [2.6, 1.125], theta_deg: 90, width: 1.2}  # office1
  - {label: window2, concept: Window, at: [28.6, 1.125], theta_deg: 90, width: 1.2}  # office3
  - {label: window3, concept: Window, at: [34, 16.075], theta_deg: -90, width: 1.2}  # office8
objects:
  # office1
  - {label: desk1, concept: Desk, pose: [1.6, 4], theta_deg: 0, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair1, concept: Chair, pose: [2.5, 4], theta_deg: 180, size: [0.5, 0.9, 0.5], colour: black}
  - {label: socket1, concept: Socket, pose: [1.25, 4], theta_deg: 0, size: [0.1, 0.1, 0.05], colour: white}
  - {label: cabinet1, concept: Cabinet, pose: [4, 1.5], theta_deg: 90, size: [1, 1.8, 0.5], colour: grey}
  # office2
  - {label: desk2, concept: Desk, pose: [8.6, 1.6], theta_deg: 90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair2, concept: Chair, pose: [8.6, 2.5], theta_deg: -90, size: [0.5, 0.9, 0.5], colour: black}
  # lab1
  - {label: cabinet2, concept: Cabinet, pose: [18.7, 4], theta_deg: 180, size: [1, 1.8, 0.5], colour: grey}
  - {label: socket2, concept: Socket, pose: [18.95, 5.6], theta_deg: 180, size: [0.1, 0.1, 0.05], colour: white}
  - {label: socket3, concept: Socket, pose: [18.95, 2.4], theta_deg: 180, size: [0.1, 0.1, 0.05], colour: white}
  - {label: desk3, concept: Desk, pose: [15, 1.6], theta_deg: 90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair3, concept: Chair, pose: [15, 2.5], theta_deg: -90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: socket4, concept: Socket, pose: [15, 1.25], theta_deg: 90, size: [0.1, 0.1, 0.05], colour: white}
  - {label: desk4, concept: Desk, pose: [12.2, 1.6], theta_deg: 90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair4, concept: Chair, pose: [12.2, 2.5], theta_deg: -90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: whiteboard1, concept: Whiteboard, pose: [11.2, 4.5], theta_deg: 0, size: [2, 1.2, 0.05], colour: white}
  # meeting_room
  - {label: table1, concept: Table, pose: [22.6, 4], theta_deg: 90, size: [2.4, 0.75, 1.2], colour: white}
  - {label: chair5, concept: Chair, pose: [22.6, 5], theta_deg: -90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: chair6, concept: Chair, pose: [22.6, 3], theta_deg: 90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: chair7, concept: Chair, pose: [24.2, 4], theta_deg: 180, size: [0.5, 0.9, 0.5], colour: black}
  - {label: chair8, concept: Chair, pose: [21, 4], theta_deg: 0, size: [0.5, 0.9, 0.5], colour: black}
  - {label: whiteboard2, concept: Whiteboard, pose: [25.95, 4], theta_deg: 180, size: [2, 1.2, 0.05], colour: white}
  - {label: socket5, concept: Socket, pose: [25.95, 5.7], theta_deg: 180, size: [0.1, 0.1, 0.05], colour: white}
  - {label: plant1, concept: Plant, pose: [19.6, 1.6], theta_deg: 45, size: [0.5, 1.2, 0.5], colour: green}
  # office3
  - {label: desk5, concept: Desk, pose: [28.6, 1.6], theta_deg: 90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair9, concept: Chair, pose: [28.6, 2.5], theta_deg: -90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: socket6, concept: Socket, pose: [28.6, 1.25], theta_deg: 90, size: [0.1, 0.1, 0.05], colour: white}
  - {label: recycle_bin1, concept: RecycleBin, pose: [30.1, 1.45], theta_deg: 90, size: [0.4, 0.6, 0.4], colour: blue}
  - {label: cabinet3, concept: Cabinet, pose: [28.6, 7.1], theta_deg: -90, size: [1, 1.8, 0.5], colour: grey}
  # lab2
  - {label: printer1, concept: Printer, pose: [37.7, 5.5], theta_deg: 180, size: [0.6, 0.5, 0.5], colour: grey}
  - {label: recycle_bin2, concept: RecycleBin, pose: [37.75, 5], theta_deg: 180, size: [0.4, 0.6, 0.4], colour: blue}
  - {label: socket7, concept: Socket, pose: [37.95, 6.7], theta_deg: 180, size: [0.1, 0.1, 0.05], colour: white}
  - {label: desk6, concept: Desk, pose: [34.5, 1.6], theta_deg: 90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair10, concept: Chair, pose: [34.5, 2.5], theta_deg: -90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: socket8, concept: Socket, pose: [34.5, 1.25], theta_deg: 90, size: [0.1, 0.1, 0.05], colour: white}
  - {label: fire_extinguisher1, concept: FireExtinguisher, pose: [31.3, 6.9], theta_deg: 0, size: [0.2, 0.6, 0.2], colour: red}
  - {label: cabinet4, concept: Cabinet, pose: [31.45, 4], theta_deg: 0, size: [1, 1.8, 0.5], colour: grey}
  # storage
  - {label: cabinet5, concept: Cabinet, pose: [41.7, 4.5], theta_deg: 180, size: [1, 1.8, 0.5], colour: grey}
  - {label: cabinet6, concept: Cabinet, pose: [41.7, 2.5], theta_deg: 180, size: [1, 1.8, 0.5], colour: grey}
  # office4
  - {label: desk7, concept: Desk, pose: [3, 15.6], theta_deg: -90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair11, concept: Chair, pose: [3, 14.7], theta_deg: 90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: plant2, concept: Plant, pose: [1.6, 15.6], theta_deg: -45, size: [0.5, 1.2, 0.5], colour: green}
  # office5
  - {label: desk8, concept: Desk, pose: [8.6, 15.6], theta_deg: -90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair12, concept: Chair, pose: [8.6, 14.7], theta_deg: 90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: socket9, concept: Socket, pose: [8.6, 15.95], theta_deg: -90, size: [0.1, 0.1, 0.05], colour: white}
  # kitchenette
  - {label: microwave1, concept: Microwave, pose: [12.4, 15.75], theta_deg: -90, size: [0.5, 0.3, 0.4], colour: black}
  - {label: coffee_machine1, concept: CoffeeMachine, pose: [13.5, 15.75], theta_deg: -90, size: [0.3, 0.4, 0.4], colour: black}
  - {label: socket10, concept: Socket, pose: [13.9, 15.95], theta_deg: -90, size: [0.1, 0.1, 0.05], colour: white}
  - {label: sink1, concept: Sink, pose: [14.6, 15.7], theta_deg: -90, size: [0.6, 0.9, 0.5], colour: white}
  - {label: fridge1, concept: Fridge, pose: [15.6, 15.5], theta_deg: 180, size: [0.7, 1.8, 0.7], colour: white}
  - {label: table2, concept: Table, pose: [13.6, 12.6], theta_deg: 0, size: [1.2, 0.75, 0.8], colour: white}
  - {label: chair13, concept: Chair, pose: [12.7, 12.6], theta_deg: 0, size: [0.5, 0.9, 0.5], colour: black}
  - {label: chair14, concept: Chair, pose: [14.5, 12.6], theta_deg: 180, size: [0.5, 0.9, 0.5], colour: black}
  - {label: recycle_bin3, concept: RecycleBin, pose: [11.5, 10.1], theta_deg: 45, size: [0.4, 0.6, 0.4], colour: blue}
  - {label: socket11, concept: Socket, pose: [11.2, 12.6], theta_deg: 0, size: [0.1, 0.1, 0.05], colour: white}
  # restroom
  - {label: toilet1, concept: Toilet, pose: [17.1, 15.6], theta_deg: -90, size: [0.4, 0.8, 0.7], colour: white}
  - {label: sink2, concept: Sink, pose: [16.55, 15.7], theta_deg: -90, size: [0.6, 0.9, 0.5], colour: white}
  # office6
  - {label: desk9, concept: Desk, pose: [21.6, 15.6], theta_deg: -90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair15, concept: Chair, pose: [21.6, 14.7], theta_deg: 90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: socket12, concept: Socket, pose: [21.6, 15.95], theta_deg: -90, size: [0.1, 0.1, 0.05], colour: white}
  - {label: recycle_bin4, concept: RecycleBin, pose: [23.1, 15.75], theta_deg: -90, size: [0.4, 0.6, 0.4], colour: blue}
  - {label: plant3, concept: Plant, pose: [23.6, 10.2], theta_deg: 135, size: [0.5, 1.2, 0.5], colour: green}
  # office7
  - {label: desk10, concept: Desk, pose: [28.6, 13], theta_deg: 180, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair16, concept: Chair, pose: [27.7, 13], theta_deg: 0, size: [0.5, 0.9, 0.5], colour: black}
  # office8
  - {label: desk11, concept: Desk, pose: [32.1, 15.6], theta_deg: -90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair17, concept: Chair, pose: [32.1, 14.7], theta_deg: 90, size: [0.5, 0.9, 0.5], colour: black}
  # office9
  - {label: desk12, concept: Desk, pose: [38.6, 13.5], theta_deg: -90, size: [1.4, 0.75, 0.7], colour: brown}
  - {label: chair18, concept: Chair, pose: [38.6, 12.6], theta_deg: 90, size: [0.5, 0.9, 0.5], colour: black}
  - {label: book_cabinet1, concept: BookCabinet, pose: [38.6, 15.75], theta_deg: -90, size: [1.2, 2, 0.4], colour: brown}
  - {label: plant4, concept: Plant, pose: [41.6, 15.6], theta_deg: -135, size: [0.5, 1.2, 0.5], colour: green}
  # corridor
  - {label: fire_extinguisher2, concept: FireExtinguisher, pose: [1.35, 8.6], theta_deg: 0, size: [0.2, 0.6, 0.2], colour: red}
  - {label: plant5, concept: Plant, pose: [2.8, 7.9], theta_deg: 90, size: [0.5, 1.2, 0.5], colour: green}
  - {label: printer2, concept: Printer, pose: [16, 9.3], theta_deg: -90, size: [0.6, 0.5, 0.5], colour: grey}
  - {label: recycle_bin5, concept: RecycleBin, pose: [16.5, 9.35], theta_deg: -90, size: [0.4, 0.6, 0.4], colour: blue}
  - {label: fire_extinguisher3, concept: FireExtinguisher, pose: [21.4, 7.7], theta_deg: 90, size: [0.2, 0.6, 0.2], colour: red}
  - {label: recycle_bin6, concept: RecycleBin, pose: [27.5, 9.35], theta_deg: -90, size: [0.4, 0.6, 0.4], colour: blue}
  - {label: socket13, concept: Socket, pose: [40.8, 7.6], theta_deg: 90, size: [0.1, 0.1, 0.05], colour: white}
  - {label: fire_extinguisher4, concept: FireExtinguisher, pose: [40.8, 9.45], theta_deg: -90, size: [0.2, 0.6, 0.2], colour: red}
people:
  - {label: luca, concept: Person, at: [3.5, 5]}  # office1
  - {label: giulia, concept: Person, at: [15.5, 4.5]}  # lab1
  - {label: marco, concept: Person, at: [13, 5]}  # lab1
  - {label: sara, concept: Person, at: [21, 6]}  # meeting_room
  - {label: paolo, concept: Person, at: [10, 8.6]}  # corridor
  - {label: anna, concept: Person, at: [33, 8.6]}  # corridor
  - {label: davide, concept: Person, at: [13.6, 11.2]}  # kitchenette
  - {label: elena, concept: Person, at: [21.6, 12.5]}  # office6
  - {label: franco, concept: Person, at: [35.5, 4.5]}  # lab2
  - {label: chiara, concept: Person, at: [38, 11.5]}  # office9
robot: {pose: [6, 8.6, 0]}
