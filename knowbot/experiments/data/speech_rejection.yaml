# Utterances for `knowbot experiments run rejection` (knowbot/experiments/speech.py).
# grammar: a small robot-command grammar (the experiment's grammar, on which the margin was
#   calibrated); in-grammar sentences are used when the grammar accepts them, out-of-grammar ones when
#   it does not.
# dev: the sentences the rejection margin's weights and offset were chosen on (MARGIN_* in
#   knowbot/language/speech.py); test: held-out sentences the experiment reports.
# out_of_grammar: chit-chat, other domains and near misses (a command with a word or a
#   construction the grammar lacks).
grammar: |
  #JSGF V1.0;
  grammar commands;
  public <command> = [<polite>] (<motion> | <bringing> | <locating> | <control> | <answer> | <category>) [please];
  <polite> = please | robot | could you [please] | can you [please];
  <place> = the (kitchen | bathroom | corridor | office | lab | printer room | dining room);
  <object> = the (cup | book | bottle | socket | fire extinguisher | emergency door | door | window | table | chair);
  <thing> = <place> | <object>;
  <motion> = (go | move | walk) to <thing> | (go | get) (near | close) to <object>;
  <bringing> = (bring | take) <object> to (<place> | me);
  <locating> = (find | look for | search for) <object>;
  <control> = stop | come back home | turn (left | right | around) | follow me | memorize this | forget <object>;
  <answer> = yes | no | (that is | it is) (right | wrong);
  <category> = this is <object> | here is <place>;
dev:
  in_grammar:
    - go to the kitchen
    - move to the bathroom
    - walk to the corridor
    - please go to the office
    - robot go to the printer room
    - go near to the socket
    - get close to the fire extinguisher
    - bring the cup to the kitchen
    - take the book to me
    - could you bring the bottle to the dining room
    - find the chair
    - look for the emergency door
    - search for the window please
    - stop
    - come back home
    - turn left
    - turn around
    - follow me
    - memorize this
    - forget the table
    - "yes"
    - "no"
    - that is right
    - it is wrong
    - this is the fire extinguisher
    - here is the lab
    - can you please take the cup to the office
    - robot find the book
    - walk to the door
    - move to the socket
    - walk to the kitchen
    - go to the bathroom please
    - robot bring the bottle to me
    - please search for the door
    - could you turn left
    - it is right please
    - this is the window
    - here is the corridor
    - move to the chair
    - find the socket please
  out_of_grammar:
   mixed:
    - what is the weather like today
    - how are you doing this morning
    - tell me a joke
    - i would like a cup of coffee
    - the stock market fell sharply yesterday
    - my favourite colour is blue
    - she sells sea shells on the sea shore
    - play some music for me
    - what time is it
    - call my mother
    - where did you put my keys
    - the quick brown fox jumps over the lazy dog
    - i am going to the cinema tonight
    - thank you very much
    - good morning everybody
    - can you hear me now
    - the meeting is at three o'clock
    - open the garage
    - cook dinner for six people
    - go to the garden
    - bring the sandwich to the kitchen
    - find the elephant
    - turn off the lights
    - go to the kitchen and make some tea
    - switch on the television
    - read me the news
    - how tall is the eiffel tower
    - order a pizza with mushrooms
    - let us play chess
    - close the curtains in the bedroom
   near misses:
    - go to the cellar
    - walk to the balcony
    - move to the elevator
    - bring the laptop to the kitchen
    - take the plate to the office
    - find the umbrella
    - look for the scissors
    - search for the remote control
    - go near the printer
    - turn on the radio
    - bring the cup to the garden
    - forget the kitchen
    - put the book on the table
    - give me the bottle
    - go back to the lab
    - this is the sofa
    - here is the garage
    - follow the man
    - walk slowly to the door
    - pick up the cup
test:
  in_grammar:
    - go to the lab
    - move to the dining room
    - walk to the office please
    - robot move to the kitchen
    - can you go to the corridor
    - go close to the window
    - get near to the table
    - please get close to the door
    - bring the book to the office
    - take the bottle to the lab
    - can you bring the cup to me
    - robot take the fire extinguisher to the corridor
    - bring the chair to the printer room please
    - find the bottle
    - search for the socket
    - could you look for the cup
    - please find the fire extinguisher
    - turn right
    - robot stop
    - follow me please
    - come back home please
    - memorize this please
    - forget the emergency door
    - "yes please"
    - "no please"
    - that is wrong
    - it is right
    - this is the table
    - this is the emergency door
    - here is the kitchen
    - here is the dining room
    - could you please walk to the bathroom
    - move to the fire extinguisher
    - walk to the window
    - look for the book please
    - robot turn around
    - take the socket to me
    - go to the emergency door
    - bring the table to the bathroom
    - can you find the door
  out_of_grammar:
   chit-chat:
    - hello there how is it going
    - nice to meet you
    - what is your name
    - do you like football
    - i had a long day at work
    - see you tomorrow
    - that was a great movie
    - happy birthday to you
    - are you a real person
    - i think it will rain later
    - my brother lives in london
    - sorry i was late this morning
    - where are you from
    - have a nice weekend
    - let me think about it
    - i love this song
    - it is very cold outside
    - we should have lunch together
    - how old are you
    - the children are playing in the park
   other domains:
    - set an alarm for seven
    - send an email to the team
    - what is the capital of france
    - book a flight to new york
    - add milk to the shopping list
    - how much does this cost
    - translate this into spanish
    - remind me to water the plants
    - show me the photos from last summer
    - turn up the volume
    - start the washing machine
    - what is two plus two
    - buy tickets for the concert
    - check my bank balance
    - lock the front door
    - schedule a meeting with anna
    - who won the election
    - record the football match
    - call a taxi for me
    - measure the temperature
   near misses:
    - go to the garage
    - bring the sandwich to the office
    - find the keys
    - walk to the staircase
    - take the cup to the garden
    - turn the lights on
    - go to the kitchen and wait there
    - clean the kitchen
    - open the window
    - bring me the book
    - search the bathroom
    - follow the corridor
    - look at the chair
    - move the table to the lab
    - throw the bottle away
    - go upstairs
    - sit on the chair
    - wash the cup
    - stop the music
    - memorize the kitchen
