about: 'Commands for the robot''s behaviours (tools/make_corpus.py): templates filled with the built-in worlds'' vocabulary,
  seed 0, and hand-written variants.'
commands:
- text: go to the stairwell
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the stairwell
- text: go to the laboratory
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the laboratory
- text: go to the kitchenette
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the kitchenette
- text: go to the hall
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the hall
- text: go to the office
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the office
- text: move to the printer
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the printer
- text: move to the bookshelf
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the bookshelf
- text: move to the emergency door
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the emergency door
- text: move to the door
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the door
- text: move to the plant
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the plant
- text: navigate to the hall
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the hall
- text: navigate to the bathroom
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the bathroom
- text: navigate to the living room
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the living room
- text: go far from the wardrobe
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: far from the wardrobe
- text: go next to the wardrobe
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: next to the wardrobe
- text: go near the table
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: near the table
- text: go on the left of the emergency door
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: on the left of the emergency door
- text: go nearest to the microwave
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: nearest to the microwave
- text: please go to the lamp next to the wardrobe
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the lamp next to the wardrobe
- text: please go to the fridge in front of the cabinet
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the fridge in front of the cabinet
- text: please go to the recycle bin near the bookshelf
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the recycle bin near the bookshelf
- text: please go to the television in front of the microwave
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the television in front of the microwave
- text: please go to the cabinet near the oven
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the cabinet near the oven
- text: walk slowly to the kitchen
  context: command
  frames:
  - name: Motion
    elements:
    - type: Manner
      text: slowly
    - type: Goal
      text: to the kitchen
- text: walk slowly to the laboratory
  context: command
  frames:
  - name: Motion
    elements:
    - type: Manner
      text: slowly
    - type: Goal
      text: to the laboratory
- text: walk slowly to the lab
  context: command
  frames:
  - name: Motion
    elements:
    - type: Manner
      text: slowly
    - type: Goal
      text: to the lab
- text: walk slowly to the living room
  context: command
  frames:
  - name: Motion
    elements:
    - type: Manner
      text: slowly
    - type: Goal
      text: to the living room
- text: walk slowly to the meeting room
  context: command
  frames:
  - name: Motion
    elements:
    - type: Manner
      text: slowly
    - type: Goal
      text: to the meeting room
- text: robot go into the kitchen
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: into the kitchen
- text: robot go into the restroom
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: into the restroom
- text: robot go into the stairwell
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: into the stairwell
- text: robot go into the corridor
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: into the corridor
- text: robot go into the office
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: into the office
- text: move towards the cabinet quickly
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: towards the cabinet
    - type: Manner
      text: quickly
- text: move towards the lamp quickly
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: towards the lamp
    - type: Manner
      text: quickly
- text: move towards the sink quickly
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: towards the sink
    - type: Manner
      text: quickly
- text: move towards the socket quickly
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: towards the socket
    - type: Manner
      text: quickly
- text: bring the box to the corridor
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the box
    - type: Goal
      text: to the corridor
- text: bring the book to the living room
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the book
    - type: Goal
      text: to the living room
- text: bring the apple to the hall
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the apple
    - type: Goal
      text: to the hall
- text: bring the cup to the hall
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the cup
    - type: Goal
      text: to the hall
- text: bring the bag to the lab
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the bag
    - type: Goal
      text: to the lab
- text: bring me the remote
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Beneficiary
      text: me
    - type: Theme
      text: the remote
- text: bring me the cup
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Beneficiary
      text: me
    - type: Theme
      text: the cup
- text: bring me the book
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Beneficiary
      text: me
    - type: Theme
      text: the book
- text: bring me the box
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Beneficiary
      text: me
    - type: Theme
      text: the box
- text: bring me the laptop
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Beneficiary
      text: me
    - type: Theme
      text: the laptop
- text: take the book to the recycle bin
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the book
    - type: Goal
      text: to the recycle bin
- text: take the phone to the whiteboard
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the phone
    - type: Goal
      text: to the whiteboard
- text: take the laptop to the door
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the laptop
    - type: Goal
      text: to the door
- text: take the mug to the plug
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the mug
    - type: Goal
      text: to the plug
- text: take the plate to the cabinet
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the plate
    - type: Goal
      text: to the cabinet
- text: carry the pillow to linda
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the pillow
    - type: Beneficiary
      text: to linda
- text: carry the plate to maria
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the plate
    - type: Beneficiary
      text: to maria
- text: carry the glass to anna
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the glass
    - type: Beneficiary
      text: to anna
- text: carry the cup to anna
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the cup
    - type: Beneficiary
      text: to anna
- text: carry the plate to anna
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the plate
    - type: Beneficiary
      text: to anna
- text: could you bring the pen to the laboratory
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Agent
      text: you
    - type: Theme
      text: the pen
    - type: Goal
      text: to the laboratory
- text: could you bring the pen to the meeting room
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Agent
      text: you
    - type: Theme
      text: the pen
    - type: Goal
      text: to the meeting room
- text: could you bring the plate to the living room
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Agent
      text: you
    - type: Theme
      text: the plate
    - type: Goal
      text: to the living room
- text: could you bring the bag to the restroom
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Agent
      text: you
    - type: Theme
      text: the bag
    - type: Goal
      text: to the restroom
- text: bring the bottle close to the door
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the bottle
    - type: Goal
      text: close to the door
- text: bring the folder close to the plug
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the folder
    - type: Goal
      text: close to the plug
- text: bring the towel next to the oven
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the towel
    - type: Goal
      text: next to the oven
- text: bring the towel in front of the wardrobe
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the towel
    - type: Goal
      text: in front of the wardrobe
- text: bring the remote in front of the whiteboard
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the remote
    - type: Goal
      text: in front of the whiteboard
- text: take the cup
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the cup
- text: take the book
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the book
- text: take the pen
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the pen
- text: take the bag
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the bag
- text: grab the pen next to the plug
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the pen next to the plug
- text: grab the cup on the left of the table
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the cup on the left of the table
- text: grab the keys far from the book cabinet
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the keys far from the book cabinet
- text: grab the folder behind the book cabinet
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the folder behind the book cabinet
- text: grab the box near the door
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the box near the door
- text: pick up the keys
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the keys
- text: pick up the bottle
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the bottle
- text: pick up the plate
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the plate
- text: pick up the towel
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the towel
- text: pick up the book
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the book
- text: get the mug from the book cabinet
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the mug
    - type: Source
      text: from the book cabinet
- text: get the laptop from the wardrobe
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the laptop
    - type: Source
      text: from the wardrobe
- text: get the keys from the coffee machine
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the keys
    - type: Source
      text: from the coffee machine
- text: get the newspaper from the recycle bin
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the newspaper
    - type: Source
      text: from the recycle bin
- text: get the phone from the desk
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the phone
    - type: Source
      text: from the desk
- text: put the newspaper on the bookshelf
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the newspaper
    - type: Goal
      text: on the bookshelf
- text: put the apple on the book cabinet
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the apple
    - type: Goal
      text: on the book cabinet
- text: put the box on the coffee machine
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the box
    - type: Goal
      text: on the coffee machine
- text: put the pillow on the bed
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the pillow
    - type: Goal
      text: on the bed
- text: put the bag on the fire extinguisher
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the bag
    - type: Goal
      text: on the fire extinguisher
- text: place the bottle in the stairwell
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the bottle
    - type: Goal
      text: in the stairwell
- text: place the mug in the kitchenette
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the mug
    - type: Goal
      text: in the kitchenette
- text: place the remote in the meeting room
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the remote
    - type: Goal
      text: in the meeting room
- text: place the keys in the living room
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the keys
    - type: Goal
      text: in the living room
- text: place the bag in the bedroom
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the bag
    - type: Goal
      text: in the bedroom
- text: find the glass
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the glass
- text: find the mug
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the mug
- text: find the folder
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the folder
- text: look for the box in the bathroom
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for the box
    - type: Ground
      text: in the bathroom
- text: look for the newspaper in the laboratory
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for the newspaper
    - type: Ground
      text: in the laboratory
- text: look for the bottle in the living room
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for the bottle
    - type: Ground
      text: in the living room
- text: look for the pen in the bedroom
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for the pen
    - type: Ground
      text: in the bedroom
- text: look for the plate in the hall
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for the plate
    - type: Ground
      text: in the hall
- text: search for maria
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for maria
- text: search for marco
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for marco
- text: search for linda
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for linda
- text: find the fridge in the laboratory
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the fridge
    - type: Ground
      text: in the laboratory
- text: find the emergency door in the corridor
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the emergency door
    - type: Ground
      text: in the corridor
- text: find the oven in the laboratory
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the oven
    - type: Ground
      text: in the laboratory
- text: find the lamp in the kitchen
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the lamp
    - type: Ground
      text: in the kitchen
- text: find the sofa in the living room
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: the sofa
    - type: Ground
      text: in the living room
- text: follow me
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
- text: follow maria
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: maria
- text: follow sara
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: sara
- text: follow john
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: john
- text: follow anna
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: anna
- text: follow me to the bedroom
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
    - type: Goal
      text: to the bedroom
- text: follow me to the hall
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
    - type: Goal
      text: to the hall
- text: follow me to the storage room
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
    - type: Goal
      text: to the storage room
- text: follow me to the living room
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
    - type: Goal
      text: to the living room
- text: follow me to the laboratory
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
    - type: Goal
      text: to the laboratory
- text: please follow me slowly
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
    - type: Manner
      text: slowly
- text: turn on the computer
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'on'
    - type: Device
      text: the computer
- text: turn on the lamp
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'on'
    - type: Device
      text: the lamp
- text: turn on the television
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'on'
    - type: Device
      text: the television
- text: turn on the radio
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'on'
    - type: Device
      text: the radio
- text: turn on the coffee machine
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'on'
    - type: Device
      text: the coffee machine
- text: switch off the television
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'off'
    - type: Device
      text: the television
- text: switch off the microwave
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'off'
    - type: Device
      text: the microwave
- text: switch off the lamp
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'off'
    - type: Device
      text: the lamp
- text: switch off the printer
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'off'
    - type: Device
      text: the printer
- text: activate the radio
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Device
      text: the radio
- text: activate the printer
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Device
      text: the printer
- text: activate the coffee machine
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Device
      text: the coffee machine
- text: activate the light
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Device
      text: the light
- text: activate the computer
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Device
      text: the computer
- text: open the door
  context: command
  frames:
  - name: Closure
    elements:
    - type: Container_portal
      text: the door
- text: close the window
  context: command
  frames:
  - name: Closure
    elements:
    - type: Container_portal
      text: the window
- text: look at me
  context: command
  frames:
  - name: Perception_active
    elements:
    - type: Phenomenon
      text: at me
- text: look at the door
  context: command
  frames:
  - name: Perception_active
    elements:
    - type: Phenomenon
      text: at the door
- text: look at the window
  context: command
  frames:
  - name: Perception_active
    elements:
    - type: Phenomenon
      text: at the window
- text: look at the chair
  context: command
  frames:
  - name: Perception_active
    elements:
    - type: Phenomenon
      text: at the chair
- text: look at the lamp
  context: command
  frames:
  - name: Perception_active
    elements:
    - type: Phenomenon
      text: at the lamp
- text: turn left
  context: command
  frames:
  - name: Change_direction
    elements:
    - type: Direction
      text: left
- text: turn right
  context: command
  frames:
  - name: Change_direction
    elements:
    - type: Direction
      text: right
- text: turn around
  context: command
  frames:
  - name: Change_direction
    elements:
    - type: Direction
      text: around
- text: memorize
  context: command
  frames:
  - name: Memorize
    elements: []
- text: memorize this
  context: command
  frames:
  - name: Memorize
    elements:
    - type: Theme
      text: this
- text: remember the bed
  context: command
  frames:
  - name: Memorize
    elements:
    - type: Theme
      text: the bed
- text: remember the oven
  context: command
  frames:
  - name: Memorize
    elements:
    - type: Theme
      text: the oven
- text: remember the desk
  context: command
  frames:
  - name: Memorize
    elements:
    - type: Theme
      text: the desk
- text: forget the printer
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the printer
- text: forget the fridge
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the fridge
- text: forget the plant
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the plant
- text: forget the emergency door
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the emergency door
- text: forget the lamp
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the lamp
- text: forget the plant far from the door
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the plant far from the door
- text: forget the cabinet nearest to the coffee machine
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the cabinet nearest to the coffee machine
- text: forget the coffee machine far from the recycle bin
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the coffee machine far from the recycle bin
- text: forget the fridge near the socket
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the fridge near the socket
- text: forget the window far from the television
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the window far from the television
- text: update the fridge
  context: command
  frames:
  - name: Update
    elements:
    - type: Theme
      text: the fridge
- text: update the socket
  context: command
  frames:
  - name: Update
    elements:
    - type: Theme
      text: the socket
- text: update the window
  context: command
  frames:
  - name: Update
    elements:
    - type: Theme
      text: the window
- text: update the book cabinet
  context: command
  frames:
  - name: Update
    elements:
    - type: Theme
      text: the book cabinet
- text: update the plant
  context: command
  frames:
  - name: Update
    elements:
    - type: Theme
      text: the plant
- text: go home
  context: command
  frames:
  - name: Home
    elements: []
- text: go back home
  context: command
  frames:
  - name: Home
    elements: []
- text: return home
  context: command
  frames:
  - name: Home
    elements: []
- text: come closer
  context: command
  frames:
  - name: Get_closer
    elements: []
- text: get closer
  context: command
  frames:
  - name: Get_closer
    elements: []
- text: come here
  context: command
  frames:
  - name: Get_closer
    elements: []
- text: stop
  context: command
  frames:
  - name: Stop
    elements: []
- text: wait
  context: command
  frames:
  - name: Stop
    elements: []
- text: halt
  context: command
  frames:
  - name: Stop
    elements: []
- text: 'yes'
  context: confirm
  frames:
  - name: 'Yes'
    elements: []
- text: yes keep it
  context: confirm
  frames:
  - name: 'Yes'
    elements: []
- text: correct
  context: confirm
  frames:
  - name: 'Yes'
    elements: []
- text: 'no'
  context: confirm
  frames:
  - name: 'No'
    elements: []
- text: no remove it
  context: confirm
  frames:
  - name: 'No'
    elements: []
- text: wrong
  context: confirm
  frames:
  - name: 'No'
    elements: []
- text: any
  context: which_place
  frames:
  - name: Any
    elements: []
- text: any one
  context: which_place
  frames:
  - name: Any
    elements: []
- text: it does not matter
  context: which_place
  frames:
  - name: Any
    elements: []
- text: the one on the left of the socket
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the one on the left of the socket
- text: the one close to the socket
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the one close to the socket
- text: the one close to the lamp
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the one close to the lamp
- text: the one close to the fire extinguisher
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the one close to the fire extinguisher
- text: the one behind the coffee machine
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the one behind the coffee machine
- text: the desk in the storage room
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the desk in the storage room
- text: the sink in the bathroom
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the sink in the bathroom
- text: the oven in the kitchen
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the oven in the kitchen
- text: the lamp in the bathroom
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the lamp in the bathroom
- text: the table in the lab
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the table in the lab
- text: this is the window
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: the window
- text: this is the fridge
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: the fridge
- text: this is the recycle bin
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: the recycle bin
- text: this is the microwave
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: the microwave
- text: this is the coffee machine
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: the coffee machine
- text: this is a wardrobe
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: a wardrobe
- text: this is a sink
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: a sink
- text: this is a book cabinet
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: a book cabinet
- text: this is a plant
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: a plant
- text: this is a plug
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: a plug
- text: it is the book cabinet
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: it
    - type: Category
      text: the book cabinet
- text: it is the fire extinguisher
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: it
    - type: Category
      text: the fire extinguisher
- text: it is the plant
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: it
    - type: Category
      text: the plant
- text: it is the oven
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: it
    - type: Category
      text: the oven
- text: it is the plug
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: it
    - type: Category
      text: the plug
- text: the coffee machine
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Category
      text: the coffee machine
- text: the fridge
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Category
      text: the fridge
- text: the bookshelf
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Category
      text: the bookshelf
- text: the sofa
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Category
      text: the sofa
- text: the wardrobe
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Category
      text: the wardrobe
- text: robot could you please go to the kitchen
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the kitchen
- text: hey robot go to the meeting room please
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the meeting room
- text: i want you to go to the fire extinguisher
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the fire extinguisher
- text: go to the socket close to the emergency door
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the socket close to the emergency door
- text: please move next to the printer
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: next to the printer
- text: head to the corridor
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the corridor
- text: drive into the storage room slowly
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: into the storage room
    - type: Manner
      text: slowly
- text: go to the recycle bin in front of the desk
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the recycle bin in front of the desk
- text: now go to the bathroom
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: to the bathroom
- text: reach the whiteboard
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: the whiteboard
- text: approach the coffee machine
  context: command
  frames:
  - name: Motion
    elements:
    - type: Goal
      text: the coffee machine
- text: please bring the cup to the kitchen
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the cup
    - type: Goal
      text: to the kitchen
- text: can you bring me a glass
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Agent
      text: you
    - type: Beneficiary
      text: me
    - type: Theme
      text: a glass
- text: take this book to the library
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: this book
    - type: Goal
      text: to the library
- text: bring the newspaper to maria
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the newspaper
    - type: Beneficiary
      text: to maria
- text: fetch me the keys
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Beneficiary
      text: me
    - type: Theme
      text: the keys
- text: carry the box into the storage room
  context: command
  frames:
  - name: Bringing
    elements:
    - type: Theme
      text: the box
    - type: Goal
      text: into the storage room
- text: grab the bottle
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the bottle
- text: please pick up the pen
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the pen
- text: take the mug on the table
  context: command
  frames:
  - name: Taking
    elements:
    - type: Theme
      text: the mug on the table
- text: put the book on the table in the kitchen
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: the book
    - type: Goal
      text: on the table in the kitchen
- text: put it on the desk
  context: command
  frames:
  - name: Placing
    elements:
    - type: Theme
      text: it
    - type: Goal
      text: on the desk
- text: find my phone
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: my phone
- text: look for the keys in the living room
  context: command
  frames:
  - name: Locating
    elements:
    - type: Sought_entity
      text: for the keys
    - type: Ground
      text: in the living room
- text: search in the office for the laptop
  context: command
  frames:
  - name: Locating
    elements:
    - type: Ground
      text: in the office
    - type: Sought_entity
      text: for the laptop
- text: follow me please
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
- text: robot follow me
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
- text: come with me
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: me
- text: follow that person
  context: command
  frames:
  - name: Cotheme
    elements:
    - type: Cotheme
      text: that person
- text: turn the light off
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Device
      text: the light
    - type: Operational_state
      text: 'off'
- text: please switch on the television
  context: command
  frames:
  - name: Change_operational_state
    elements:
    - type: Operational_state
      text: 'on'
    - type: Device
      text: the television
- text: please turn left
  context: command
  frames:
  - name: Change_direction
    elements:
    - type: Direction
      text: left
- text: memorize this object
  context: command
  frames:
  - name: Memorize
    elements:
    - type: Theme
      text: this object
- text: remember this
  context: command
  frames:
  - name: Memorize
    elements:
    - type: Theme
      text: this
- text: robot memorize
  context: command
  frames:
  - name: Memorize
    elements: []
- text: forget the cabinet in the meeting room
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the cabinet in the meeting room
- text: delete the chair
  context: command
  frames:
  - name: Forget
    elements:
    - type: Theme
      text: the chair
- text: go to your base
  context: command
  frames:
  - name: Home
    elements: []
- text: come closer please
  context: command
  frames:
  - name: Get_closer
    elements: []
- text: stop please
  context: command
  frames:
  - name: Stop
    elements: []
- text: stop moving
  context: command
  frames:
  - name: Stop
    elements: []
- text: yeah
  context: confirm
  frames:
  - name: 'Yes'
    elements: []
- text: that is right
  context: confirm
  frames:
  - name: 'Yes'
    elements: []
- text: nope
  context: confirm
  frames:
  - name: 'No'
    elements: []
- text: whichever
  context: which_place
  frames:
  - name: Any
    elements: []
- text: the one close to the emergency door
  context: which_place
  frames:
  - name: Specification
    elements:
    - type: Description
      text: the one close to the emergency door
- text: this is my desk
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: this
    - type: Category
      text: my desk
- text: that is the fire extinguisher
  context: categorize
  frames:
  - name: Being_in_category
    elements:
    - type: Item
      text: that
    - type: Category
      text: the fire extinguisher
