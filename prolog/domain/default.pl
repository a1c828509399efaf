/*  knowbot's default domain knowledge for homes and offices (thesis §3.2.1).

    Facts only; knowbot reads them as data (read_term, never consulted), so this file and a user's own
    domain file may contain exactly these forms:

      c(Concept, Parent, Words).        Concept is-a Parent; Words are extra names (synonyms), strings.
                                        The concept's own name, split at capitals, is always a name
                                        ("BookCabinet" is "book cabinet"). Parent `top` only for the
                                        three top classes Area, StructuralElement, Object.
      abstract(Concept).                a category: the target of a "more generic" look-up from a
                                        specific word only when it is not abstract.
      size(Concept, [Wmin,Wmax], [Hmin,Hmax], [Dmin,Dmax]).   typical size in metres (any may be `_`).
      usually_in(Concept, AreaConcept). default location, used only when the world knows nothing.

    A user file adds concepts and words (a word may name several concepts: it is then ambiguous).
*/

% ---- the three top classes ---------------------------------------------------------------------
c('Area', top, ["place", "location", "area"]).
c('StructuralElement', top, ["structural element"]).
c('Object', top, ["object", "thing", "item"]).
abstract('Area'). abstract('StructuralElement'). abstract('Object').

% ---- areas -------------------------------------------------------------------------------------
c('Room', 'Area', ["room"]).                          abstract('Room').
c('Corridor', 'Area', ["corridor", "hallway", "passageway", "aisle"]).
c('Hall', 'Area', ["hall", "entrance hall", "lobby", "foyer"]).
c('Office', 'Room', ["office", "study", "studio office"]).
c('Studio', 'Room', ["studio"]).
c('Laboratory', 'Room', ["lab", "laboratory", "robotics lab"]).
c('MeetingRoom', 'Room', ["meeting room", "conference room", "seminar room"]).
c('Classroom', 'Room', ["classroom", "lecture room", "lecture hall"]).
c('Library', 'Room', ["library"]).
c('StorageRoom', 'Room', ["storage room", "storeroom", "store room", "storage"]).
c('Stairwell', 'Area', ["stairwell", "staircase", "stair well"]).
c('Restroom', 'Room', ["restroom", "toilets", "lavatory", "wc", "gents", "ladies"]).
c('Kitchen', 'Room', ["kitchen", "cooking area"]).
c('Kitchenette', 'Kitchen', ["kitchenette", "coffee room", "coffee corner", "break room"]).
c('LivingRoom', 'Room', ["living room", "livingroom", "lounge", "sitting room"]).
c('DiningRoom', 'Room', ["dining room", "diningroom"]).
c('Bedroom', 'Room', ["bedroom", "bed room"]).
c('Bathroom', 'Room', ["bathroom", "shower room", "washroom"]).
c('Pantry', 'Room', ["pantry", "larder"]).
c('Garage', 'Room', ["garage"]).
c('Garden', 'Area', ["garden", "yard", "backyard"]).
c('Balcony', 'Area', ["balcony", "terrace"]).
c('Corner', 'Area', ["corner"]).

% ---- structural elements -----------------------------------------------------------------------
c('Door', 'StructuralElement', ["door", "doorway", "entrance", "gate"]).
c('EmergencyDoor', 'Door', ["emergency door", "emergency exit", "fire exit", "fire door", "exit"]).
c('Window', 'StructuralElement', ["window", "casement", "porthole"]).
c('Wall', 'StructuralElement', ["wall"]).
c('Stairs', 'StructuralElement', ["stairs", "stairway", "steps", "staircase"]).
c('Elevator', 'StructuralElement', ["elevator", "lift"]).
c('Column', 'StructuralElement', ["column", "pillar"]).
c('Fences', 'StructuralElement', ["fence", "fences"]).
c('Blinds', 'StructuralElement', ["blinds", "shutter", "shutters"]).

% ---- furniture ---------------------------------------------------------------------------------
c('Furniture', 'Object', ["furniture"]).              abstract('Furniture').
c('Table', 'Furniture', ["table"]).
c('DiningTable', 'Table', ["dining table", "kitchen table"]).
c('SideTable', 'Table', ["side table", "end table", "coffee table", "night table"]).
c('StorageTable', 'Table', ["storage table"]).
c('Bedstand', 'SideTable', ["bedstand", "nightstand", "bedside table"]).
c('Desk', 'Table', ["desk", "writing desk", "work desk"]).
c('Counter', 'Furniture', ["counter", "worktop", "bar", "servery"]).
c('Chair', 'Furniture', ["chair", "seat"]).
c('Armchair', 'Chair', ["armchair"]).
c('OfficeChair', 'Chair', ["office chair", "swivel chair"]).
c('Stool', 'Chair', ["stool"]).
c('Bench', 'Furniture', ["bench"]).
c('Couch', 'Furniture', ["couch", "settee"]).
c('Sofa', 'Couch', ["sofa"]).
c('Bed', 'Furniture', ["bed", "bunk", "futon", "sofa bed", "fourposter"]).
c('Cabinet', 'Furniture', ["cabinet", "filing cabinet"]).
c('BookCabinet', 'Cabinet', ["book cabinet", "bookcase"]).
c('Bookshelf', 'Furniture', ["bookshelf", "bookshelves", "shelf", "shelves"]).
c('Cupboard', 'Cabinet', ["cupboard"]).
c('Wardrobe', 'Cabinet', ["wardrobe", "armoire"]).
c('Closet', 'Furniture', ["closet", "cloakroom"]).
c('Drawer', 'Furniture', ["drawer", "chest of drawers", "dresser"]).
c('Locker', 'Cabinet', ["locker"]).

% ---- appliances and devices --------------------------------------------------------------------
c('Appliance', 'Object', ["appliance"]).              abstract('Appliance').
c('Fridge', 'Appliance', ["fridge", "refrigerator", "freezer"]).
c('Oven', 'Appliance', ["oven"]).
c('Microwave', 'Appliance', ["microwave", "microwave oven"]).
c('Stove', 'Appliance', ["stove", "cooker", "hob", "burner", "griddle"]).
c('Dishwasher', 'Appliance', ["dishwasher"]).
c('WashingMachine', 'Appliance', ["washing machine", "washer"]).
c('Kettle', 'Appliance', ["kettle"]).
c('Toaster', 'Appliance', ["toaster"]).
c('CoffeeMachine', 'Appliance', ["coffee machine", "coffee maker", "espresso machine"]).
c('VendingMachine', 'Appliance', ["vending machine", "snack machine"]).
c('WaterDispenser', 'Appliance', ["water dispenser", "water cooler"]).
c('Boiler', 'Appliance', ["boiler", "water heater"]).
c('Heater', 'Appliance', ["heater"]).
c('Radiator', 'Heater', ["radiator"]).
c('AirConditioner', 'Appliance', ["air conditioner", "ac unit"]).
c('Fan', 'Appliance', ["fan"]).
c('Device', 'Object', ["device", "gadget"]).          abstract('Device').
c('Television', 'Device', ["television", "tv", "telly", "flat screen"]).
c('Radio', 'Device', ["radio"]).
c('RemoteControl', 'Device', ["remote", "remote control"]).
c('Recorder', 'Device', ["recorder", "dvd", "dvd player"]).
c('Console', 'Device', ["console", "game console"]).
c('Computer', 'Device', ["computer", "pc", "personal computer", "macintosh", "pocketpc"]).
c('Laptop', 'Computer', ["laptop", "notebook computer"]).
c('Monitor', 'Device', ["monitor", "screen", "display"]).
c('Printer', 'Device', ["printer", "copier", "photocopier"]).
c('Projector', 'Device', ["projector", "beamer"]).
c('Phone', 'Device', ["phone", "telephone", "handset"]).
c('Cellphone', 'Phone', ["cellphone", "cell phone", "mobile", "mobile phone", "smartphone"]).
c('Tablet', 'Device', ["tablet"]).
c('Router', 'Device', ["router", "modem"]).
c('Wifi', 'Router', ["wifi", "wi-fi", "access point"]).
c('Thermostat', 'Device', ["thermostat"]).
c('Speaker', 'Device', ["speaker", "loudspeaker"]).
c('Camera', 'Device', ["camera"]).
c('Clock', 'Device', ["clock", "wall clock"]).
c('Wristwatch', 'Clock', ["wristwatch", "watch"]).
c('Light', 'Device', ["light", "lamp", "lights"]).
c('Lamp', 'Light', ["lamp", "floor lamp", "desk lamp"]).
c('Switch', 'Device', ["switch", "light switch", "dimmer"]).
c('Socket', 'Device', ["socket", "plug", "power socket", "outlet", "power outlet"]).
c('Robot', 'Device', ["robot", "you", "yourself"]).

% ---- safety and building equipment -------------------------------------------------------------
c('SafetyEquipment', 'Object', ["safety equipment"]). abstract('SafetyEquipment').
c('FireExtinguisher', 'SafetyEquipment', ["fire extinguisher", "extinguisher"]).
c('FireAlarm', 'SafetyEquipment', ["fire alarm", "alarm"]).
c('FirstAidKit', 'SafetyEquipment', ["first aid kit", "first aid box"]).
c('RecycleBin', 'Object', ["recycle bin", "recycling bin", "bin", "trash can", "trash bin",
                           "garbage can", "waste bin", "wastebasket", "dustbin", "rubbish bin"]).
c('Bin', 'RecycleBin', []).
c('Garbage', 'Object', ["garbage", "trash", "rubbish"]).
c('Board', 'Object', ["board", "notice board", "bulletin board"]).
c('Whiteboard', 'Board', ["whiteboard", "white board"]).
c('Blackboard', 'Board', ["blackboard", "chalkboard"]).
c('Poster', 'Object', ["poster"]).
c('Picture', 'Object', ["picture", "painting", "photo", "frame"]).
c('Mirror', 'Object', ["mirror"]).
c('Plant', 'Object', ["plant", "potted plant", "flower pot"]).
c('Flower', 'Plant', ["flower", "flowers"]).
c('Vase', 'Object', ["vase"]).
c('Handle', 'Object', ["handle", "door handle", "knob"]).
c('Tap', 'Object', ["tap", "faucet"]).
c('Sink', 'Object', ["sink", "washbasin", "basin"]).
c('Toilet', 'Object', ["toilet", "toilet bowl"]).
c('Bathtub', 'Object', ["bathtub", "bath", "tub"]).
c('Shower', 'Object', ["shower", "cubicle", "shower cubicle"]).
c('Box', 'Object', ["box", "crate", "carton"]).
c('Case', 'Box', ["case"]).
c('Basket', 'Object', ["basket"]).
c('Bag', 'Object', ["bag", "backpack", "handbag"]).
c('Umbrella', 'Object', ["umbrella"]).
c('Tray', 'Object', ["tray"]).

% ---- household items and tableware -------------------------------------------------------------
c('Tableware', 'Object', ["tableware", "dishes"]).   abstract('Tableware').
c('Cup', 'Tableware', ["cup", "mug", "coffee cup"]).
c('Glass', 'Tableware', ["glass", "tumbler"]).
c('Plate', 'Tableware', ["plate", "dish"]).
c('Bowl', 'Tableware', ["bowl"]).
c('Jar', 'Tableware', ["jar", "beaker", "container"]).
c('Bottle', 'Tableware', ["bottle", "flask", "nursing bottle"]).
c('Can', 'Tableware', ["can", "tin"]).
c('Pan', 'Tableware', ["pan", "frying pan", "pot", "saucepan"]).
c('Cutlery', 'Object', ["cutlery", "silverware"]).   abstract('Cutlery').
c('Utensil', 'Cutlery', ["utensil"]).
c('Fork', 'Cutlery', ["fork"]).
c('Knife', 'Cutlery', ["knife"]).
c('Spoon', 'Cutlery', ["spoon"]).
c('Napkin', 'Object', ["napkin", "serviette"]).
c('Tablecloth', 'Object', ["tablecloth", "table cloth"]).
c('Towel', 'Object', ["towel"]).
c('Rag', 'Object', ["rag"]).
c('Cloth', 'Rag', ["cloth"]).
c('Sponge', 'Object', ["sponge"]).
c('Scrubby', 'Sponge', ["scrubby"]).
c('CascadePod', 'Object', ["cascade pod", "detergent pod"]).
c('Soap', 'Object', ["soap", "shampoo"]).
c('Pillow', 'Object', ["pillow", "cushion", "pillowcase"]).
c('Blanket', 'Object', ["blanket"]).
c('Keys', 'Object', ["keys", "key"]).
c('Wallet', 'Object', ["wallet", "purse"]).
c('Glasses', 'Object', ["glasses", "eye glass", "spectacles"]).
c('Cigarettes', 'Object', ["cigarettes", "cigarette", "spliff"]).
c('Scissors', 'Object', ["scissors"]).
c('Tool', 'Object', ["tool"]).                        abstract('Tool').
c('Screwdriver', 'Tool', ["screwdriver"]).
c('Wrench', 'Tool', ["wrench", "spanner"]).
c('Hammer', 'Tool', ["hammer"]).
c('Aspirin', 'Object', ["aspirin", "pill", "pills", "medicine"]).

% ---- stationery and reading --------------------------------------------------------------------
c('Book', 'Object', ["book", "novel", "textbook", "guidebook", "booklet", "autobiography"]).
c('Magazine', 'Book', ["magazine"]).
c('Catalogue', 'Book', ["catalogue", "catalog"]).
c('Newspaper', 'Object', ["newspaper", "paper"]).
c('Paper', 'Object', ["paper", "document", "report", "sheet"]).
c('Folder', 'Object', ["folder", "binder"]).
c('Envelope', 'Object', ["envelope"]).
c('Postcard', 'Object', ["postcard", "card"]).
c('Message', 'Object', ["message", "note"]).
c('Pen', 'Object', ["pen", "pencil", "marker"]).
c('Press', 'Object', ["press"]).

% ---- clothes -----------------------------------------------------------------------------------
c('Clothes', 'Object', ["clothes", "clothing"]).
c('Coat', 'Clothes', ["coat", "overcoat"]).
c('Jacket', 'Clothes', ["jacket"]).
c('Hoodie', 'Clothes', ["hoodie", "sweatshirt", "sweater"]).
c('T-shirt', 'Clothes', ["t-shirt", "tshirt", "shirt"]).
c('Pants', 'Clothes', ["pants", "trousers", "jeans"]).
c('Hat', 'Clothes', ["hat", "cap"]).
c('Shoes', 'Clothes', ["shoes", "shoe", "sneakers"]).
c('Slippers', 'Shoes', ["slippers"]).

% ---- food and drinks (GPSR and HuRIC) ----------------------------------------------------------
c('Food', 'Object', ["food"]).                        abstract('Food').
c('Fruit', 'Food', ["fruit"]).
c('Apple', 'Fruit', ["apple"]).
c('Orange', 'Fruit', ["orange"]).
c('Paprika', 'Fruit', ["paprika"]).
c('Banana', 'Fruit', ["banana"]).
c('Bread', 'Food', ["bread", "loaf"]).
c('Cereals', 'Food', ["cereals", "cereal"]).
c('Corn', 'Food', ["corn"]).
c('Pasta', 'Food', ["pasta"]).
c('Noodles', 'Food', ["noodles"]).
c('Sausages', 'Food', ["sausages", "sausage"]).
c('Yogurt', 'Food', ["yogurt", "yoghurt"]).
c('Mayo', 'Food', ["mayo", "mayonnaise"]).
c('Mustard', 'Food', ["mustard"]).
c('Snack', 'Food', ["snack", "snacks"]).
c('Pringles', 'Snack', ["pringles"]).
c('Crackers', 'Snack', ["crackers"]).
c('PotatoChips', 'Snack', ["potato chips", "chips", "crisps"]).
c('Drink', 'Food', ["drink", "beverage"]).
c('Water', 'Drink', ["water"]).
c('Coffee', 'Drink', ["coffee"]).
c('Milk', 'Drink', ["milk"]).
c('Juice', 'Drink', ["juice"]).
c('OrangeJuice', 'Juice', ["orange juice"]).
c('GrapeJuice', 'Juice', ["grape juice"]).
c('ChocolateDrink', 'Drink', ["chocolate drink", "chocolate milk"]).
c('Coke', 'Drink', ["coke", "cola"]).
c('Sprite', 'Drink', ["sprite", "soda"]).
c('Beer', 'Drink', ["beer"]).
c('Wine', 'Drink', ["wine"]).

% ---- people and body ---------------------------------------------------------------------------
c('Person', 'Object', ["person", "people", "man", "woman", "guy", "user", "friend", "mother", "me", "somebody", "someone",
                       "father", "mom", "dad", "child", "kid", "baby", "boy", "girl", "lady", "gentleman",
                       "secretary", "professor", "teacher", "student", "doctor", "nurse", "boss", "colleague",
                       "visitor", "guest", "customer", "owner", "neighbour", "neighbor", "grandma", "grandpa"]).
c('Head', 'Object', ["head"]).
c('Hair', 'Object', ["hair"]).
c('Deck', 'Object', ["deck"]).

% ---- typical sizes (metres) --------------------------------------------------------------------
size('Socket', [0.04,0.35], [0.04,0.25], [0.0,0.12]).
size('Switch', [0.04,0.2], [0.04,0.2], [0.0,0.08]).
size('FireExtinguisher', [0.1,0.45], [0.3,1.1], [0.1,0.45]).
size('RecycleBin', [0.2,0.8], [0.3,1.3], [0.2,0.8]).
size('Cabinet', [0.3,2.5], [0.4,2.6], [0.25,1.0]).
size('Desk', [0.6,3.0], [0.6,0.9], [0.4,1.5]).
size('Table', [0.4,4.0], [0.3,1.2], [0.4,2.5]).
size('Chair', [0.3,1.0], [0.4,1.4], [0.3,1.0]).
size('Fridge', [0.4,1.2], [0.5,2.2], [0.4,0.9]).
size('Television', [0.3,2.2], [0.2,1.3], [0.02,0.6]).
size('Sofa', [1.0,3.5], [0.5,1.2], [0.6,1.3]).
size('Bed', [0.8,2.3], [0.3,1.2], [1.7,2.3]).
size('Printer', [0.3,1.5], [0.2,1.6], [0.3,1.0]).
size('Whiteboard', [0.5,4.0], [0.4,1.6], [0.0,0.6]).
size('Door', [0.6,2.5], [1.8,3.0], [0.0,0.3]).
size('Plant', [0.1,1.5], [0.1,2.5], [0.1,1.5]).
size('Cup', [0.04,0.15], [0.05,0.2], [0.04,0.15]).
size('Bottle', [0.04,0.15], [0.1,0.45], [0.04,0.15]).
size('Person', [0.3,1.0], [1.0,2.1], [0.2,0.8]).
size('Bookshelf', [0.4,2.5], [0.6,2.4], [0.2,0.5]).
size('BookCabinet', [0.4,2.5], [0.6,2.4], [0.25,0.6]).
size('Wardrobe', [0.5,3.0], [1.5,2.4], [0.45,0.75]).
size('Lamp', [0.15,0.6], [0.2,2.0], [0.15,0.6]).
size('Oven', [0.45,0.95], [0.4,0.95], [0.5,0.7]).
size('Microwave', [0.4,0.65], [0.25,0.4], [0.3,0.55]).
size('CoffeeMachine', [0.15,0.5], [0.25,0.6], [0.2,0.5]).
size('Sink', [0.35,1.2], [0.15,1.0], [0.35,0.65]).
size('Toilet', [0.33,0.5], [0.35,0.85], [0.55,0.8]).
size('Bathtub', [1.4,1.9], [0.4,0.7], [0.65,0.9]).

% ---- default locations (only when the world knowledge has nothing) ------------------------------
usually_in('Fridge', 'Kitchen').
usually_in('Oven', 'Kitchen').
usually_in('Microwave', 'Kitchen').
usually_in('Stove', 'Kitchen').
usually_in('Dishwasher', 'Kitchen').
usually_in('Sink', 'Kitchen').
usually_in('Kettle', 'Kitchen').
usually_in('CoffeeMachine', 'Kitchenette').
usually_in('Cutlery', 'Kitchen').
usually_in('Tableware', 'Kitchen').
usually_in('Food', 'Kitchen').
usually_in('Drink', 'Kitchen').
usually_in('Sofa', 'LivingRoom').
usually_in('Couch', 'LivingRoom').
usually_in('Television', 'LivingRoom').
usually_in('Bed', 'Bedroom').
usually_in('Wardrobe', 'Bedroom').
usually_in('Bedstand', 'Bedroom').
usually_in('Pillow', 'Bedroom').
usually_in('Toilet', 'Bathroom').
usually_in('Bathtub', 'Bathroom').
usually_in('Shower', 'Bathroom').
usually_in('Towel', 'Bathroom').
usually_in('Soap', 'Bathroom').
usually_in('DiningTable', 'DiningRoom').
usually_in('Desk', 'Office').
usually_in('OfficeChair', 'Office').
usually_in('Printer', 'Office').
usually_in('Computer', 'Office').
usually_in('Whiteboard', 'MeetingRoom').
usually_in('Projector', 'MeetingRoom').
usually_in('Book', 'Library').
usually_in('Bookshelf', 'LivingRoom').
usually_in('FireExtinguisher', 'Corridor').
usually_in('EmergencyDoor', 'Corridor').
usually_in('VendingMachine', 'Corridor').
usually_in('Plant', 'Garden').
