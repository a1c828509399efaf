# 78 commands over the office world (knowbot/sim/worlds/office_world.yaml), as 26 students would write
# them after looking at pictures of the environment, three each (thesis §3.4: 50 unambiguous, 28 ambiguous).
# Every command uses at least one spatial relation. `gold` lists the object(s) the command can mean:
# exactly one for an unambiguous command, every candidate (two or more) for an ambiguous one.
#
# The gold follows these definitions exactly (the reasoner implements them; the gold was written from the
# world file's geometry, and tests/python/test_worlds.py re-derives it with its own checker):
#   positions   the objects' / doors' (x, y); d = Euclidean distance in metres.
#   next to     d < 1.0 m                      near / close to / beside   d < 2.5 m
#   not next to d >= 1.0 m                     far from                   d >= 2.5 m
#   nearest / closest   the candidate of that concept with the least d;   furthest   the greatest d.
#   directions  use the reference object's front theta, cones of +-45 deg around:
#               in front of = theta, on the left of = theta - 90 deg (the left of a person standing in
#               front of the object, facing it), behind = theta + 180 deg, on the right of = theta + 90 deg,
#               each limited to d < 3.0 m.
#   in ROOM     the object lies in that room (a room label such as lab1, meeting_room, kitchenette, or a
#               room concept: "the lab" = any Laboratory, "an office" = any Office).
#   A relation to a reference phrase that matches several objects means "to any of them".
#   A chain "X rel1 Y rel2 Z" nests to the right: X rel1 (Y rel2 Z).
# Every relation decision that matters for a gold set is clear of the borders: distances at least 0.4 m
# from the 1.0 / 2.5 / 3.0 m thresholds, angles at least 12 deg from the cone borders, and a superlative's
# winner at least 0.4 m ahead of the runner-up (cells quantise positions by up to ~0.3 m). The gold does
# not depend on whether a BookCabinet counts as a Cabinet, a Desk as a Table or the EmergencyDoor as a Door.
# Words: "plug" = socket, "bin" / "trash can" = recycle bin, "extinguisher" = fire extinguisher,
# "bookcase" / "book cabinet" = BookCabinet, "emergency exit" = the emergency door.
commands:
  - {text: "go to the socket near the emergency door", gold: [socket13], ambiguous: false}
  - {text: "take me to the fire extinguisher close to the emergency exit", gold: [fire_extinguisher4], ambiguous: false}
  - {text: "reach the plug nearest to the emergency door", gold: [socket13], ambiguous: false}
  - {text: "the extinguisher furthest from the emergency door", gold: [fire_extinguisher2], ambiguous: false}
  - {text: "the socket on the left of the cabinet in lab 1", gold: [socket2], ambiguous: false}
  - {text: "go to the plug to the right of the cabinet in lab1", gold: [socket3], ambiguous: false}
  - {text: "move near the socket next to the desk in office 1", gold: [socket1], ambiguous: false}
  - {text: "go to the whiteboard in the lab", gold: [whiteboard1], ambiguous: false}
  - {text: "the socket on the left of the whiteboard in the meeting room", gold: [socket5], ambiguous: false}
  - {text: "go to the chair behind the table in the meeting room", gold: [chair6], ambiguous: false}
  - {text: "move to the chair in front of the table in the meeting room", gold: [chair5], ambiguous: false}
  - {text: "the chair on the left of the table in the meeting room", gold: [chair7], ambiguous: false}
  - {text: "reach the chair to the right of the meeting room table", gold: [chair8], ambiguous: false}
  - {text: "take me to the chair in front of the whiteboard in the meeting room", gold: [chair7], ambiguous: false}
  - {text: "the plant in the meeting room", gold: [plant1], ambiguous: false}
  - {text: "the socket next to the coffee machine", gold: [socket10], ambiguous: false}
  - {text: "go to the sink beside the coffee machine", gold: [sink1], ambiguous: false}
  - {text: "take me to the trash can in the kitchenette", gold: [recycle_bin3], ambiguous: false}
  - {text: "the sink far from the coffee machine", gold: [sink2], ambiguous: false}
  - {text: "the recycle bin on the left of the desk next to the window", gold: [recycle_bin1], ambiguous: false}
  - {text: "go to the desk next to the window", gold: [desk5], ambiguous: false}
  - {text: "the plug next to the desk beside the window", gold: [socket6], ambiguous: false}
  - {text: "reach the recycle bin next to the printer in lab 2", gold: [recycle_bin2], ambiguous: false}
  - {text: "go to the bin closest to the printer in the lab", gold: [recycle_bin2], ambiguous: false}
  - {text: "the socket on the left of the printer in lab 2", gold: [socket7], ambiguous: false}
  - {text: "take me to the fire extinguisher in lab 2", gold: [fire_extinguisher1], ambiguous: false}
  - {text: "go to the cabinet closest to the emergency door", gold: [cabinet5], ambiguous: false}
  - {text: "the cabinet furthest from the emergency exit", gold: [cabinet1], ambiguous: false}
  - {text: "the cabinet near the window", gold: [cabinet1], ambiguous: false}
  - {text: "the extinguisher near the plant in the corridor", gold: [fire_extinguisher2], ambiguous: false}
  - {text: "move near the bin next to the printer in the corridor", gold: [recycle_bin5], ambiguous: false}
  - {text: "the bin to the right of the desk in office 6", gold: [recycle_bin4], ambiguous: false}
  - {text: "go to the bookcase behind the desk in office 9", gold: [book_cabinet1], ambiguous: false}
  - {text: "the desk in front of the book cabinet", gold: [desk12], ambiguous: false}
  - {text: "the chair in front of the desk in front of the bookcase", gold: [chair18], ambiguous: false}
  - {text: "reach the plant close to the desk in office 4", gold: [plant2], ambiguous: false}
  - {text: "go to the printer that is not next to the bin in lab 2", gold: [printer2], ambiguous: false}
  - {text: "the plug next to the desk in office 5", gold: [socket9], ambiguous: false}
  - {text: "the chair behind the table in the kitchenette", gold: [chair13], ambiguous: false}
  - {text: "take me to the chair in front of the desk next to the window", gold: [chair9], ambiguous: false}
  - {text: "the chair in front of the desk near the plant in office 4", gold: [chair11], ambiguous: false}
  - {text: "the plug furthest from the coffee machine", gold: [socket13], ambiguous: false}
  - {text: "go to the bin closest to the coffee machine", gold: [recycle_bin3], ambiguous: false}
  - {text: "the fire extinguisher closest to the printer in lab 2", gold: [fire_extinguisher4], ambiguous: false}
  - {text: "reach the extinguisher nearest to the bookcase", gold: [fire_extinguisher4], ambiguous: false}
  - {text: "the window near the desk in office 8", gold: [window3], ambiguous: false}
  - {text: "the sink next to the toilet", gold: [sink2], ambiguous: false}
  - {text: "go to the sink not next to the toilet", gold: [sink1], ambiguous: false}
  - {text: "the socket near the printer", gold: [socket7], ambiguous: false}
  - {text: "the whiteboard near a socket", gold: [whiteboard2], ambiguous: false}
  - {text: "go to the socket near the cabinet in lab 1", gold: [socket2, socket3], ambiguous: true}
  - {text: "a plug close to a desk", gold: [socket1, socket4, socket6, socket8, socket9, socket12], ambiguous: true}
  - {text: "take me to the cabinet in the storage room", gold: [cabinet5, cabinet6], ambiguous: true}
  - {text: "go to the desk in lab 1", gold: [desk3, desk4], ambiguous: true}
  - {text: "the fire extinguisher in the corridor", gold: [fire_extinguisher2, fire_extinguisher3, fire_extinguisher4], ambiguous: true}
  - {text: "the plug in the kitchenette", gold: [socket10, socket11], ambiguous: true}
  - {text: "the chair in front of a desk in lab 1", gold: [chair3, chair4], ambiguous: true}
  - {text: "reach the extinguisher far from the emergency door", gold: [fire_extinguisher1, fire_extinguisher2, fire_extinguisher3], ambiguous: true}
  - {text: "the chair close to the table in the meeting room", gold: [chair5, chair6, chair7, chair8], ambiguous: true}
  - {text: "the socket in lab 2", gold: [socket7, socket8], ambiguous: true}
  - {text: "a socket in a laboratory", gold: [socket2, socket3, socket4, socket7, socket8], ambiguous: true}
  - {text: "the desk next to a socket", gold: [desk1, desk3, desk5, desk6, desk8, desk9], ambiguous: true}
  - {text: "move near the cabinet in the lab", gold: [cabinet2, cabinet4], ambiguous: true}
  - {text: "the bin next to the printer", gold: [recycle_bin2, recycle_bin5], ambiguous: true}
  - {text: "the plant in an office", gold: [plant2, plant3, plant4], ambiguous: true}
  - {text: "the chair in front of a desk next to a socket", gold: [chair1, chair3, chair9, chair10, chair12, chair15], ambiguous: true}
  - {text: "the recycle bin near a desk", gold: [recycle_bin1, recycle_bin4], ambiguous: true}
  - {text: "the window not next to the desk in office 3", gold: [window1, window3], ambiguous: true}
  - {text: "the socket far from the coffee machine", gold: [socket1, socket2, socket3, socket4, socket5, socket6, socket7, socket8, socket9, socket11, socket12, socket13], ambiguous: true}
  - {text: "go to the printer near a bin", gold: [printer1, printer2], ambiguous: true}
  - {text: "the chair in the kitchenette", gold: [chair13, chair14], ambiguous: true}
  - {text: "take me to the trash can in the corridor", gold: [recycle_bin5, recycle_bin6], ambiguous: true}
  - {text: "a plug beside a cabinet", gold: [socket2, socket3], ambiguous: true}
  - {text: "the chair behind a table", gold: [chair6, chair13], ambiguous: true}
  - {text: "the bin in an office", gold: [recycle_bin1, recycle_bin4], ambiguous: true}
  - {text: "go to a chair in the meeting room", gold: [chair5, chair6, chair7, chair8], ambiguous: true}
  - {text: "the socket next to a desk in an office", gold: [socket1, socket6, socket9, socket12], ambiguous: true}
  - {text: "the chair in front of a desk in an office", gold: [chair1, chair2, chair9, chair11, chair12, chair15, chair16, chair17, chair18], ambiguous: true}
