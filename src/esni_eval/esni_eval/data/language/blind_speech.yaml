# ESNI blind spoken-command evaluation set: sentences of blind_text.yaml that make sense
# spoken aloud, written as a speech recogniser returns them (lower case, no punctuation),
# with the same expect. It includes the paper's five example commands, rephrased.
#
# FROZEN 2026-12-17, written before anyone tuned the parser to it by an engineer who had not
# read the parser's rules or code nor the held-out tests.
#
# NEVER TUNE TO THIS SET: a change made because one of these sentences failed makes the set
# a development set. Report figures on it as blind, and only as long as that holds.
#
# No text here (nor any sentence of its typed original split at . ? !) equals a train,
# heldout or templates line of esni_language/data/commands.yaml after lower-casing and
# stripping punctuation. Grammar of expect: see blind_text.yaml.

frozen: 2026-12-17
commands:
  # --- Bring -----------------------------------------------------------------------------
  - {text: "would you be a dear and fetch my reading glasses i left them by the bed",
     expect: "Bring[glasses, user]"}
  - {text: "my feet are freezing could you fetch the blanket from the bedroom",
     expect: "Bring[blanket, user]"}
  - {text: "i'm in the living room could you bring me my pills please",
     expect: "Bring[medicine, living_room]"}
  - {text: "could you bring me some fruit not the apple the banana",
     expect: "Bring[banana, user]"}
  - {text: "could you go to the kitchen and then bring me an orange",
     expect: "Bring[orange, user]"}
  - {text: "i can't read a thing without them bring me the thing i read with would you",
     expect: "Bring[glasses, user]"}
  - {text: "dear i'm thirsty could you bring me a bottle of water i'm sitting on the patio",
     expect: "Bring[water_bottle, balcony]"}
  - {text: "it's nearly eight o'clock i need my medication", expect: "Bring[medicine, user]"}
  - {text: "oh i've left my keys in the kitchen could you bring them to me",
     expect: "Bring[keys, user]"}
  - {text: "i'm in the bathroom and there's no towel could you bring one",
     expect: "Bring[towel, bathroom]"}
  - {text: "bring the water bottle to the study no to the bedroom",
     expect: "Bring[water_bottle, bedroom]"}
  - {text: "could you pass me the telephone i need to ring my daughter",
     expect: "Bring[phone, user]"}
  - {text: "um bring me the the apple", expect: "Bring[apple, user]"}
  - {text: "uh could you fetch my my glasses please", expect: "Bring[glasses, user]"}
  - {text: "bring me the er banana", expect: "Bring[banana, user]"}
  - {text: "i would like a banana i'm in the bedroom", expect: "Bring[banana, bedroom]"}
  - {text: "we have guests out on the balcony could you take them some fruit",
     expect: "Bring[fruit, balcony]"}
  - {text: "get me the apple no sorry the orange", expect: "Bring[orange, user]"}
  - {text: "fetch me my phone i'm in the kitchen", expect: "Bring[phone, kitchen]"}
  - {text: "could you bring my slip my blanket to the lounge",
     expect: "Bring[blanket, living_room]"}
  - {text: "bring two oranges to the living room", expect: "Bring[orange, living_room]"}
  - {text: "go to the kitchen and then bring me a cup", expect: "Bring[cup, user]"}
  - {text: "take the book to the the studio please", expect: "Bring[book, studio]"}
  - {text: "i need my pills i'm in the bathroom", expect: "Bring[medicine, bathroom]"}
  - {text: "can you get me something to drink please i'm on the terrace",
     expect: "Bring[drink, balcony]"}
  - {text: "um could you bring the remote control over here", expect: "Bring[remote, user]"}
  - {text: "please take the towel out to the balcony", expect: "Bring[towel, balcony]"}
  - {text: "bring my laptop to the bedroom no the study", expect: "Bring[computer, studio]"}
  - {text: "would you be a dear and bring me my book", expect: "Bring[book, user]"}
  - {text: "fetch the newspaper and then bring it to me in the living room",
     expect: "Bring[newspaper, living_room]"}
  - {text: "i'm cold could you bring me a blanket", expect: "Bring[blanket, user]"}
  - {text: "pick up the keys and then put them on the dining table",
     expect: "Bring[keys, dining_table]"}
  - {text: "bring me my mobile please it's in the bedroom", expect: "Bring[phone, user]"}
  - {text: "er can you bring an apple to the to the balcony", expect: "Bring[apple, balcony]"}
  - {text: "bring me one banana and then come back", expect: "Bring[banana, user]"}
  - {text: "my hands are dry i mean wet could you fetch a hand towel",
     expect: "Bring[towel, user]"}
  - {text: "i'd like some fruit please", expect: "Bring[fruit, user]"}
  # --- Find ------------------------------------------------------------------------------
  - {text: "have you seen my reading glasses anywhere", expect: "Find[glasses]"}
  - {text: "i've lost the remote again could you look for it", expect: "Find[remote]"}
  - {text: "where on earth did i put my keys", expect: "Find[keys]"}
  - {text: "could you find my phone i think i left it in the bedroom", expect: "Find[phone]"}
  - {text: "hey where has my computer gone i cannot find it anywhere", expect: "Find[computer]"}
  - {text: "um where are my my glasses", expect: "Find[glasses]"}
  - {text: "where did i leave the the remote", expect: "Find[remote]"}
  - {text: "have you seen my phone i've looked all over", expect: "Find[phone]"}
  - {text: "can you look for my keys not my phone my keys", expect: "Find[keys]"}
  - {text: "where is the blanket the blue one", expect: "Find[blanket]"}
  - {text: "find the cup and then tell me where it is", expect: "Find[cup]"}
  - {text: "where's my medication i need to know", expect: "Find[medicine]"}
  - {text: "i can't find the paper where is it", expect: "Find[newspaper]"}
  - {text: "where did i put my novel", expect: "Find[book]"}
  # --- Navigate --------------------------------------------------------------------------
  - {text: "would you come to the room where i sleep please", expect: "Navigate[bedroom]"}
  - {text: "please go to the room where i cook", expect: "Navigate[kitchen]"}
  - {text: "i'm in the lounge could you come here please", expect: "Navigate[living_room]"}
  - {text: "could you come to the bedroom and help me", expect: "Navigate[bedroom]"}
  - {text: "come here please i need you", expect: "Navigate[user]"}
  - {text: "go to the kit go to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "um can you come to the the living room", expect: "Navigate[living_room]"}
  - {text: "go to the bathroom and then wait there", expect: "Navigate[bathroom]"}
  - {text: "come to me i'm in the bedroom", expect: "Navigate[bedroom]"}
  - {text: "please go to the study no sorry the balcony", expect: "Navigate[balcony]"}
  - {text: "can you come over here", expect: "Navigate[user]"}
  - {text: "go and stand next to the washing machine", expect: "Navigate[washing_machine]"}
  - {text: "would you go to the loo and wait for me", expect: "Navigate[bathroom]"}
  - {text: "go to where i sleep", expect: "Navigate[bedroom]"}
  - {text: "come and find me i'm in the front room", expect: "Navigate[living_room]"}
  # --- Swap ------------------------------------------------------------------------------
  - {text: "i'm about to have a shower could you switch my clothes and my toothbrush",
     expect: "Swap[cloth, toothbrush]"}
  - {text: "could you swap the book and the newspaper round please",
     expect: "Swap[book, newspaper]"}
  - {text: "um swap the the orange and the apple", expect: "Swap[orange, apple]"}
  - {text: "can you switch my pills and my glasses", expect: "Swap[medicine, glasses]"}
  - {text: "swap the towel and the toothbrush no the towel and the clothes",
     expect: "Swap[towel, cloth]"}
  - {text: "exchange the newspaper with the remote control please",
     expect: "Swap[newspaper, remote]"}
  - {text: "would you be a dear and swap the keys and the mobile", expect: "Swap[keys, phone]"}
  - {text: "switch the cup and the banana round", expect: "Swap[cup, banana]"}
  # --- Statement and Cancel --------------------------------------------------------------
  - {text: "just so you know i'm in the study now", expect: "Statement[studio]"}
  - {text: "oh never mind i don't need it after all", expect: "Cancel"}
  - {text: "i'm in the kitchen making a sandwich", expect: "Statement[kitchen]"}
  - {text: "no no stop don't bother", expect: "Cancel"}
  - {text: "actually forget about it i'll do it myself", expect: "Cancel"}
  - {text: "i'm sitting in the lounge", expect: "Statement[living_room]"}
  # --- Refusals --------------------------------------------------------------------------
  - {text: "my feet are cold could you fetch my slippers", expect: "Refusal[unknown_word]"}
  - {text: "where is my hearing aid", expect: "Refusal[unknown_word]"}
  - {text: "fetch my handbag from the bedroom", expect: "Refusal[unknown_word]"}
  - {text: "bring the telly into the bedroom", expect: "Refusal[immovable]"}
  - {text: "could you swap the sofa and the blanket round", expect: "Refusal[immovable]"}
  - {text: "um swap the towel around", expect: "Refusal[swap_one]"}
  - {text: "bring me that over there", expect: "Refusal[missing]"}
  - {text: "fetch the remote and the phone please", expect: "Refusal[ambiguous]"}
  - {text: "please call my son and tell him i'm fine", expect: "Refusal[outside]"}
  - {text: "good morning how did you sleep", expect: "Refusal[outside]"}
