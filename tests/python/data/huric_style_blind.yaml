about: blind HuRIC-style commands written without the parser's grammar (for measuring generalisation)
commands:
  - text: "please go to the reception desk"
    frames:
      - {name: Motion, lexical_unit: go, elements: [{type: Goal, text: "to the reception desk"}]}
  - text: "walk quickly to the garage"
    frames:
      - {name: Motion, lexical_unit: walk, elements: [{type: Manner, text: "quickly"}, {type: Goal, text: "to the garage"}]}
  - text: "move slowly towards the printer next to the window"
    frames:
      - {name: Motion, lexical_unit: move, elements: [{type: Manner, text: "slowly"}, {type: Goal, text: "towards the printer next to the window"}]}
  - text: "could you go into the office of professor rossi"
    frames:
      - {name: Motion, lexical_unit: go, elements: [{type: Goal, text: "into the office of professor rossi"}]}
  - text: "head to john 's desk"
    frames:
      - {name: Motion, lexical_unit: head, elements: [{type: Goal, text: "to john 's desk"}]}
  - text: "go through the corridor to the laboratory"
    frames:
      - {name: Motion, lexical_unit: go, elements: [{type: Path, text: "through the corridor"}, {type: Goal, text: "to the laboratory"}]}
  - text: "come here please"
    frames:
      - {name: Motion, lexical_unit: come, elements: [{type: Goal, text: "here"}]}
  - text: "navigate to the meeting room carefully"
    frames:
      - {name: Motion, lexical_unit: navigate, elements: [{type: Goal, text: "to the meeting room"}, {type: Manner, text: "carefully"}]}
  - text: "reach the armchair in front of the fireplace"
    frames:
      - {name: Motion, lexical_unit: reach, elements: [{type: Goal, text: "the armchair in front of the fireplace"}]}
  - text: "go behind the sofa"
    frames:
      - {name: Motion, lexical_unit: go, elements: [{type: Goal, text: "behind the sofa"}]}
  - text: "move to the left of the bookcase"
    frames:
      - {name: Motion, lexical_unit: move, elements: [{type: Goal, text: "to the left of the bookcase"}]}
  - text: "please drive to the kitchen along the hallway"
    frames:
      - {name: Motion, lexical_unit: drive, elements: [{type: Goal, text: "to the kitchen"}, {type: Path, text: "along the hallway"}]}
  - text: "bring me the remote control"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Beneficiary, text: "me"}, {type: Theme, text: "the remote control"}]}
  - text: "could you bring the stapler to my office"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Agent, text: "you"}, {type: Theme, text: "the stapler"}, {type: Goal, text: "to my office"}]}
  - text: "fetch the newspaper from the porch"
    frames:
      - {name: Bringing, lexical_unit: fetch, elements: [{type: Theme, text: "the newspaper"}, {type: Source, text: "from the porch"}]}
  - text: "please bring anna her glasses"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Beneficiary, text: "anna"}, {type: Theme, text: "her glasses"}]}
  - text: "carry the towels to the bathroom upstairs"
    frames:
      - {name: Bringing, lexical_unit: carry, elements: [{type: Theme, text: "the towels"}, {type: Goal, text: "to the bathroom upstairs"}]}
  - text: "take these documents to paul"
    frames:
      - {name: Bringing, lexical_unit: take, elements: [{type: Theme, text: "these documents"}, {type: Beneficiary, text: "to paul"}]}
  - text: "bring the cup on the counter to the living room"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Theme, text: "the cup on the counter"}, {type: Goal, text: "to the living room"}]}
  - text: "bring me a glass of water from the kitchen"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Beneficiary, text: "me"}, {type: Theme, text: "a glass of water"}, {type: Source, text: "from the kitchen"}]}
  - text: "bring the lamp next to the armchair"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Theme, text: "the lamp"}, {type: Goal, text: "next to the armchair"}]}
  - text: "would you take the plates into the dining room"
    frames:
      - {name: Bringing, lexical_unit: take, elements: [{type: Agent, text: "you"}, {type: Theme, text: "the plates"}, {type: Goal, text: "into the dining room"}]}
  - text: "bring maria 's jacket to the entrance"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Theme, text: "maria 's jacket"}, {type: Goal, text: "to the entrance"}]}
  - text: "deliver this package to the secretary"
    frames:
      - {name: Bringing, lexical_unit: deliver, elements: [{type: Theme, text: "this package"}, {type: Beneficiary, text: "to the secretary"}]}
  - text: "carry the vase from the table to the shelf"
    frames:
      - {name: Bringing, lexical_unit: carry, elements: [{type: Theme, text: "the vase"}, {type: Source, text: "from the table"}, {type: Goal, text: "to the shelf"}]}
  - text: "carefully bring the glasses to the sink"
    frames:
      - {name: Bringing, lexical_unit: bring, elements: [{type: Theme, text: "the glasses"}, {type: Goal, text: "to the sink"}]}
  - text: "grab the keys on the desk"
    frames:
      - {name: Taking, lexical_unit: grab, elements: [{type: Theme, text: "the keys on the desk"}]}
  - text: "take the umbrella from the closet"
    frames:
      - {name: Taking, lexical_unit: take, elements: [{type: Theme, text: "the umbrella"}, {type: Source, text: "from the closet"}]}
  - text: "please get the towel behind the door"
    frames:
      - {name: Taking, lexical_unit: get, elements: [{type: Theme, text: "the towel behind the door"}]}
  - text: "collect the mail from the mailbox"
    frames:
      - {name: Taking, lexical_unit: collect, elements: [{type: Theme, text: "the mail"}, {type: Source, text: "from the mailbox"}]}
  - text: "grab my wallet"
    frames:
      - {name: Taking, lexical_unit: grab, elements: [{type: Theme, text: "my wallet"}]}
  - text: "take the mug in front of the coffee machine"
    frames:
      - {name: Taking, lexical_unit: take, elements: [{type: Theme, text: "the mug in front of the coffee machine"}]}
  - text: "could you take luca 's notebook from the shelf"
    frames:
      - {name: Taking, lexical_unit: take, elements: [{type: Theme, text: "luca 's notebook"}, {type: Source, text: "from the shelf"}]}
  - text: "put my glasses on the nightstand"
    frames:
      - {name: Placing, lexical_unit: put, elements: [{type: Theme, text: "my glasses"}, {type: Goal, text: "on the nightstand"}]}
  - text: "set the plate on the table in the kitchen"
    frames:
      - {name: Placing, lexical_unit: set, elements: [{type: Theme, text: "the plate"}, {type: Goal, text: "on the table in the kitchen"}]}
  - text: "please put the flowers next to the window"
    frames:
      - {name: Placing, lexical_unit: put, elements: [{type: Theme, text: "the flowers"}, {type: Goal, text: "next to the window"}]}
  - text: "place the keyboard in front of the monitor"
    frames:
      - {name: Placing, lexical_unit: place, elements: [{type: Theme, text: "the keyboard"}, {type: Goal, text: "in front of the monitor"}]}
  - text: "put the shoes under the bed"
    frames:
      - {name: Placing, lexical_unit: put, elements: [{type: Theme, text: "the shoes"}, {type: Goal, text: "under the bed"}]}
  - text: "find the scissors in the office"
    frames:
      - {name: Locating, lexical_unit: find, elements: [{type: Sought_entity, text: "the scissors"}, {type: Ground, text: "in the office"}]}
  - text: "look for paolo 's umbrella"
    frames:
      - {name: Locating, lexical_unit: look, elements: [{type: Sought_entity, text: "for paolo 's umbrella"}]}
  - text: "search for the charger on the left of the television"
    frames:
      - {name: Locating, lexical_unit: search, elements: [{type: Sought_entity, text: "for the charger"}, {type: Ground, text: "on the left of the television"}]}
  - text: "please locate the fire extinguisher"
    frames:
      - {name: Locating, lexical_unit: locate, elements: [{type: Sought_entity, text: "the fire extinguisher"}]}
  - text: "could you find my glasses near the sink"
    frames:
      - {name: Locating, lexical_unit: find, elements: [{type: Sought_entity, text: "my glasses"}, {type: Ground, text: "near the sink"}]}
  - text: "look for a pen in the drawer of the desk"
    frames:
      - {name: Locating, lexical_unit: look, elements: [{type: Sought_entity, text: "for a pen"}, {type: Ground, text: "in the drawer of the desk"}]}
  - text: "search the bedroom for my keys"
    frames:
      - {name: Locating, lexical_unit: search, elements: [{type: Ground, text: "the bedroom"}, {type: Sought_entity, text: "for my keys"}]}
  - text: "find mary"
    frames:
      - {name: Locating, lexical_unit: find, elements: [{type: Sought_entity, text: "mary"}]}
  - text: "find the red mug behind the coffee machine"
    frames:
      - {name: Locating, lexical_unit: find, elements: [{type: Sought_entity, text: "the red mug"}, {type: Ground, text: "behind the coffee machine"}]}
  - text: "follow sarah to the garden"
    frames:
      - {name: Cotheme, lexical_unit: follow, elements: [{type: Cotheme, text: "sarah"}, {type: Goal, text: "to the garden"}]}
  - text: "please follow me quickly"
    frames:
      - {name: Cotheme, lexical_unit: follow, elements: [{type: Cotheme, text: "me"}, {type: Manner, text: "quickly"}]}
  - text: "accompany the guest to the exit"
    frames:
      - {name: Cotheme, lexical_unit: accompany, elements: [{type: Cotheme, text: "the guest"}, {type: Goal, text: "to the exit"}]}
  - text: "follow the woman in the red dress carefully"
    frames:
      - {name: Cotheme, lexical_unit: follow, elements: [{type: Cotheme, text: "the woman in the red dress"}, {type: Manner, text: "carefully"}]}
  - text: "switch off the lights in the kitchen"
    frames:
      - {name: Change_operational_state, lexical_unit: switch, elements: [{type: Operational_state, text: "off"}, {type: Device, text: "the lights in the kitchen"}]}
  - text: "please turn the radio on"
    frames:
      - {name: Change_operational_state, lexical_unit: turn, elements: [{type: Device, text: "the radio"}, {type: Operational_state, text: "on"}]}
  - text: "turn off the heater next to the bed"
    frames:
      - {name: Change_operational_state, lexical_unit: turn, elements: [{type: Operational_state, text: "off"}, {type: Device, text: "the heater next to the bed"}]}
  - text: "open the fridge in the kitchen"
    frames:
      - {name: Closure, lexical_unit: open, elements: [{type: Containing_object, text: "the fridge in the kitchen"}]}
  - text: "close the door of the bathroom"
    frames:
      - {name: Closure, lexical_unit: close, elements: [{type: Container_portal, text: "the door of the bathroom"}]}
  - text: "please shut the window behind the desk"
    frames:
      - {name: Closure, lexical_unit: shut, elements: [{type: Container_portal, text: "the window behind the desk"}]}
  - text: "enter the conference room"
    frames:
      - {name: Arriving, lexical_unit: enter, elements: [{type: Goal, text: "the conference room"}]}
  - text: "please enter jack 's bedroom"
    frames:
      - {name: Arriving, lexical_unit: enter, elements: [{type: Goal, text: "jack 's bedroom"}]}
  - text: "arrive at the main entrance"
    frames:
      - {name: Arriving, lexical_unit: arrive, elements: [{type: Goal, text: "at the main entrance"}]}
  - text: "plug the charger into the socket"
    frames:
      - {name: Attaching, lexical_unit: plug, elements: [{type: Item, text: "the charger"}, {type: Goal, text: "into the socket"}]}
  - text: "connect the laptop to the projector"
    frames:
      - {name: Attaching, lexical_unit: connect, elements: [{type: Item, text: "the laptop"}, {type: Goal, text: "to the projector"}]}
  - text: "turn left"
    frames:
      - {name: Change_direction, lexical_unit: turn, elements: [{type: Direction, text: "left"}]}
  - text: "please turn to your right"
    frames:
      - {name: Change_direction, lexical_unit: turn, elements: [{type: Direction, text: "to your right"}]}
  - text: "give me the salt"
    frames:
      - {name: Giving, lexical_unit: give, elements: [{type: Recipient, text: "me"}, {type: Theme, text: "the salt"}]}
  - text: "give the book to laura"
    frames:
      - {name: Giving, lexical_unit: give, elements: [{type: Theme, text: "the book"}, {type: Recipient, text: "to laura"}]}
  - text: "hand me the scissors on the desk"
    frames:
      - {name: Giving, lexical_unit: hand, elements: [{type: Recipient, text: "me"}, {type: Theme, text: "the scissors on the desk"}]}
  - text: "drop the bag on the floor"
    frames:
      - {name: Releasing, lexical_unit: drop, elements: [{type: Theme, text: "the bag"}, {type: Goal, text: "on the floor"}]}
  - text: "leave the keys next to the door"
    frames:
      - {name: Releasing, lexical_unit: leave, elements: [{type: Theme, text: "the keys"}, {type: Goal, text: "next to the door"}]}
  - text: "look at the painting behind the sofa"
    frames:
      - {name: Perception_active, lexical_unit: look, elements: [{type: Phenomenon, text: "at the painting behind the sofa"}]}
  - text: "please watch the front door"
    frames:
      - {name: Perception_active, lexical_unit: watch, elements: [{type: Phenomenon, text: "the front door"}]}
  - text: "touch the screen of the tablet"
    frames:
      - {name: Manipulation, lexical_unit: touch, elements: [{type: Entity, text: "the screen of the tablet"}]}
  - text: "check if the back door is locked"
    frames:
      - {name: Inspecting, lexical_unit: check, elements: [{type: Ground, text: "the back door"}, {type: Desired_state, text: "locked"}]}
  - text: "go to the kitchen and find the milk in the fridge"
    frames:
      - {name: Motion, lexical_unit: go, elements: [{type: Goal, text: "to the kitchen"}]}
      - {name: Locating, lexical_unit: find, elements: [{type: Sought_entity, text: "the milk"}, {type: Ground, text: "in the fridge"}]}
  - text: "open the drawer and take the scissors"
    frames:
      - {name: Closure, lexical_unit: open, elements: [{type: Containing_object, text: "the drawer"}]}
      - {name: Taking, lexical_unit: take, elements: [{type: Theme, text: "the scissors"}]}
  - text: "take the cup from the table and put it in the sink"
    frames:
      - {name: Taking, lexical_unit: take, elements: [{type: Theme, text: "the cup"}, {type: Source, text: "from the table"}]}
      - {name: Placing, lexical_unit: put, elements: [{type: Theme, text: "it"}, {type: Goal, text: "in the sink"}]}
  - text: "find my keys then bring them to me"
    frames:
      - {name: Locating, lexical_unit: find, elements: [{type: Sought_entity, text: "my keys"}]}
      - {name: Bringing, lexical_unit: bring, elements: [{type: Theme, text: "them"}, {type: Beneficiary, text: "to me"}]}
  - text: "go to the office and turn on the printer"
    frames:
      - {name: Motion, lexical_unit: go, elements: [{type: Goal, text: "to the office"}]}
      - {name: Change_operational_state, lexical_unit: turn, elements: [{type: Operational_state, text: "on"}, {type: Device, text: "the printer"}]}
  - text: "turn right then walk slowly to the elevator"
    frames:
      - {name: Change_direction, lexical_unit: turn, elements: [{type: Direction, text: "right"}]}
      - {name: Motion, lexical_unit: walk, elements: [{type: Manner, text: "slowly"}, {type: Goal, text: "to the elevator"}]}
  - text: "grab the bottle of water and give it to giulia"
    frames:
      - {name: Taking, lexical_unit: grab, elements: [{type: Theme, text: "the bottle of water"}]}
      - {name: Giving, lexical_unit: give, elements: [{type: Theme, text: "it"}, {type: Recipient, text: "to giulia"}]}
